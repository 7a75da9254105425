// Operator settings as JSON (see settings.hpp). Unknown keys are ignored and a wrong type
// keeps the default, so an older or hand-edited file never stops the GUI from starting.
#include "ramanbench/platform/settings.hpp"

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::platform {
namespace {

using nlohmann::json;

template <class T>
void get(const json& j, const char* key, T& out) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const json::exception&) {
    // wrong type: keep the default
  }
}

}  // namespace

std::filesystem::path default_settings_path() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg != '\0')
    return std::filesystem::path(xdg) / "ramanbench" / "gui.json";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::filesystem::path(home) / ".config" / "ramanbench" / "gui.json";
  return "ramanbench-gui.json";
}

Result<void> load_settings(const std::filesystem::path& path, gui::UiState& s) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {};
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const json j = json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail(Errc::parse_error, path.string() + ": not a JSON object");
  get(j, "uri", s.uri);
  get(j, "power_mw", s.power_mw);
  get(j, "wavelength_nm", s.wavelength_nm);
  get(j, "integration_ms", s.integration_ms);
  get(j, "accumulations", s.accumulations);
  get(j, "save_path", s.save_path);
  int unit = static_cast<int>(s.display_unit);
  get(j, "display_unit", unit);
  if (unit >= 0 && unit <= 2) s.display_unit = static_cast<spectra::XUnit>(unit);
  get(j, "show_raw", s.show_raw);
  get(j, "show_dark", s.show_dark);
  get(j, "show_baseline", s.show_baseline);
  get(j, "show_corrected", s.show_corrected);
  get(j, "show_bands", s.show_bands);
  get(j, "show_peaks", s.show_peaks);
  get(j, "trajectory_path", s.trajectory_path);
  get(j, "scenario_path", s.scenario_path);
  get(j, "plan_path", s.plan_path);
  if (j.contains("processing") && j["processing"].is_object()) {
    const json& p = j["processing"];
    get(p, "baseline", s.processing.baseline);
    get(p, "baseline_lambda_log10", s.processing.baseline_lambda_log10);
    get(p, "baseline_max_iterations", s.processing.baseline_max_iterations);
    get(p, "baseline_tolerance", s.processing.baseline_tolerance);
    get(p, "peaks", s.processing.peaks);
    get(p, "peak_threshold_sigma", s.processing.peak_threshold_sigma);
    get(p, "peak_min_separation_px", s.processing.peak_min_separation_px);
  }
  return {};
}

Result<void> save_settings(const std::filesystem::path& path, const gui::UiState& s) {
  const auto& p = s.processing;
  const json j = {{"uri", s.uri},
                  {"power_mw", s.power_mw},
                  {"wavelength_nm", s.wavelength_nm},
                  {"integration_ms", s.integration_ms},
                  {"accumulations", s.accumulations},
                  {"save_path", s.save_path},
                  {"display_unit", static_cast<int>(s.display_unit)},
                  {"show_raw", s.show_raw},
                  {"show_dark", s.show_dark},
                  {"show_baseline", s.show_baseline},
                  {"show_corrected", s.show_corrected},
                  {"show_bands", s.show_bands},
                  {"show_peaks", s.show_peaks},
                  {"trajectory_path", s.trajectory_path},
                  {"scenario_path", s.scenario_path},
                  {"plan_path", s.plan_path},
                  {"processing",
                   {{"baseline", p.baseline},
                    {"baseline_lambda_log10", p.baseline_lambda_log10},
                    {"baseline_max_iterations", p.baseline_max_iterations},
                    {"baseline_tolerance", p.baseline_tolerance},
                    {"peaks", p.peaks},
                    {"peak_threshold_sigma", p.peak_threshold_sigma},
                    {"peak_min_separation_px", p.peak_min_separation_px}}}};
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  return write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace ramanbench::platform
