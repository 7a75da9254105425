// `ramanbench gui`: the frame loop over the DeviceBench (the real device workers).
#pragma once

#include <filesystem>
#include <string>

namespace ramanbench::platform {

struct GuiOptions {
  bool sim = false;                  // connect sim:laser, sim:wasatch-785?sample=polystyrene (live) and sim:power-meter
  bool sim_emission = false;         // simulation only: arm and switch emission on at start (screenshots)
  std::string laser_uri;             // connect at start (overrides --sim's laser)
  std::string spectrometer_uri;      // connect at start (overrides --sim's spectrometer)
  std::string power_meter_uri;       // connect at start (overrides --sim's power meter)
  int frames = 0;                    // > 0: render this many frames, then exit
  std::filesystem::path screenshot;  // with frames: PNG of the last frame
  std::filesystem::path settings;    // empty: default_settings_path()
};

// Returns the exit code; errors are one line on stderr.
int run_gui(const GuiOptions& options);

}  // namespace ramanbench::platform
