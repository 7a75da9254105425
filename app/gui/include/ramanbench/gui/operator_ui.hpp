// The operator screen as a function (docs/gui.md, "The UI as a function"): draw_operator_ui(UiState&, const UiInputs&)
// draws one frame and returns the intents the operator expressed. It touches no device,
// GLFW, GL, clock or file, so the same code runs headless in tests and on screen.
#pragma once

#include <string>
#include <vector>

#include "ramanbench/core/ui_model.hpp"
#include "ramanbench/gui/spectrum_plot.hpp"

namespace ramanbench::gui {

// The spectrum as drawn: x in the display unit (ascending), the series and markers with it.
struct DisplaySpectrum {
  std::uint64_t sequence = 0;
  spectra::XUnit unit = spectra::XUnit::pixel;
  std::vector<double> x, y, dark, baseline, corrected;
  std::vector<PlotPeak> peaks;
  std::vector<PlotBand> bands;
};

// What only the UI owns: plot view, display unit, edits in progress, panel choices. The
// operator-settings subset is persisted by app/platform.
struct UiState {
  PlotView plot;
  spectra::XUnit display_unit = spectra::XUnit::raman_shift_cm1;
  bool show_raw = true, show_dark = false, show_baseline = true, show_corrected = true;
  bool show_bands = true, show_peaks = true;
  // Edit fields (what the operator is typing; commands carry them when an edit finishes).
  std::string uri = "sim:wasatch-785?sample=polystyrene";
  float power_mw = 100;
  double wavelength_nm = 785;
  // Whether the edit fields were fitted to the connected laser's ranges since it connected.
  bool laser_fields_fitted = false;
  float integration_ms = 10;
  int accumulations = 1;
  std::string save_path = "spectrum.csv";
  core::ProcessingSettings processing;
  std::string trajectory_path = "assets/trajectories/drive0708_0-300s.csv";
  std::string scenario_path = "assets/scenarios/butterfly_drive0708.toml";
  std::string plan_path = "assets/plans/polystyrene_repeats.toml";
  float left_panel_width = 420;
  // Derived each frame.
  DisplaySpectrum display;
  std::string unit_reason[3];  // why a unit is unavailable, empty when it is available
  int frames = 0;
};

std::vector<core::UiCommand> draw_operator_ui(UiState& state, const core::UiInputs& in);

// Production look: dark style, sizes scaled by `scale` (content scale of the window).
void apply_operator_style(float scale);

// The key that triggers STOP from anywhere (ImGuiKey_Escape in the host's io.KeyMap).
inline constexpr const char* k_stop_shortcut = "Esc";

// Builds state.display from the spectrum for the chosen unit; fills unit_reason. Exposed for
// tests; draw_operator_ui calls it when the sequence or unit changes.
void update_display(UiState& state, const core::UiInputs& in);

}  // namespace ramanbench::gui
