// `ramanbench devices`: USB spectrometers from the known VID:PID table, HID devices, serial
// ports and configured instruments, each with the URI that opens it.
#include <fmt/core.h>

#include <cstdlib>
#include <memory>

#include "cli/commands.hpp"
#include "cli/paths.hpp"
#include "ramanbench/instruments/camera_discovery.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"

namespace ramanbench::cli {
namespace {

struct DevicesArgs {
  std::vector<std::string> config_dirs;
  bool udev_rules = false;
};

void print_section(std::string_view title, const std::vector<instruments::DiscoveredDevice>& list) {
  fmt::print("{}:\n", title);
  if (list.empty()) fmt::print("  (none)\n");
  for (const auto& d : list) fmt::print("  {:<44} {}{}{}\n", d.uri, d.name, d.detail.empty() ? "" : "  -- ", d.detail);
}

int run_devices(const DevicesArgs& a) {
  if (a.udev_rules) {
    fmt::print("{}", instruments::udev_rules_text());
    return 0;
  }
  fmt::print("known USB spectrometers:");
  for (const auto& m : instruments::known_usb_spectrometers())
    fmt::print(" {:04x}:{:04x} {};", m.vendor_id, m.product_id, m.name);
  fmt::print("\n");
  print_section("USB spectrometers", instruments::discover_usb_spectrometers());
  print_section("HID devices", instruments::discover_hid_devices());
  print_section("HID power meters", instruments::discover_power_meters());
  print_section("serial ports", instruments::discover_serial_ports());
  if (const auto cameras = instruments::discover_cameras(); cameras.empty())
    fmt::print("cameras (V4L2):\n  (none: no /dev/video* capture device)\n");
  else
    print_section("cameras (V4L2)", cameras);
  std::vector<instruments::DiscoveredDevice> configured;
  auto dirs = a.config_dirs;
  if (dirs.empty()) {
    dirs.push_back((assets_dir() / "devices").string());
    if (const char* home = std::getenv("HOME")) dirs.push_back(std::string(home) + "/.config/ramanbench/instruments");
  }
  for (const auto& d : dirs) {
    auto found = instruments::discover_configured(d);
    configured.insert(configured.end(), found.begin(), found.end());
  }
  print_section("configured instruments", configured);
  fmt::print(
      "simulated spectrometers: sim:usb2000plus, sim:usb4000, sim:wasatch-785 (?sample=polystyrene|cyclohexane|"
      "silicon|rb-film&laser=NM:MW|off)\n");
  fmt::print("simulated power meter: sim:power-meter (?coupling=F&offset_mw=X&noise_mw=S&laser=NM:MW|off)\n");
  fmt::print(
      "camera spectrometers: camera://INDEX or camera:///dev/videoN, camera-file://PATTERN_OR_VIDEO "
      "(?calibration=FILE), sim:camera (?sample=...&laser=NM:MW|off&lamp=neon)\n");
  return 0;
}

}  // namespace

void add_devices_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<DevicesArgs>();
  CLI::App* cmd = root.add_subcommand("devices",
                                      "List attached USB spectrometers, HID devices, serial ports and "
                                      "configured instruments");
  cmd->add_option("--config-dir", args->config_dirs,
                  "Folder of instrument *.toml files with uri = \"...\" "
                  "(default: assets/devices and ~/.config/ramanbench/instruments)");
  cmd->add_flag("--udev-rules", args->udev_rules,
                "Print the udev rules for the known spectrometers (what "
                "assets/udev/60-ramanbench.rules holds) and exit");
  cmd->callback([args, &run] { run = [args] { return run_devices(*args); }; });
}

}  // namespace ramanbench::cli
