// The operator screen: one full-screen root window laid out in code (1.86 has no docking):
// a top bar with the always-visible STOP and the three laser indicators, the full-width red
// emission banner, the control panels on the left, the plot and the log on the right, and a
// status bar.
#include "ramanbench/gui/operator_ui.hpp"

#include <fmt/format.h>

#include "ui_widgets.hpp"

namespace ramanbench::gui {
namespace {

using namespace detail;

constexpr const char* k_unit_names[] = {"px", "nm", "cm⁻¹"};

void top_bar(const core::UiInputs& in, Commands& out) {
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4{0.55f, 0.05f, 0.05f, 1.0f});
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4{0.75f, 0.10f, 0.10f, 1.0f});
  ImGui::PushStyleColor(ImGuiCol_ButtonActive, ImVec4{0.95f, 0.15f, 0.15f, 1.0f});
  const std::string label = fmt::format("  STOP ({})  ", k_stop_shortcut);
  if (button(label.c_str(), "stop", true, nullptr, {0, ImGui::GetFrameHeight() * 1.4f}))
    out.emplace_back(core::cmd::Stop{});
  ImGui::PopStyleColor(3);
  const LaserView v = laser_view(in.device);
  ImGui::SameLine(0, 24);
  ImGui::BeginGroup();
  indicator("Interlock", v.interlock_text.c_str(), v.interlock_colour);
  ImGui::SameLine(0, 24);
  indicator("Armed", v.armed_text.c_str(), v.armed_colour);
  ImGui::SameLine(0, 24);
  indicator("Emission", v.emission_text.c_str(), v.emission_colour);
  ImGui::EndGroup();
}

void emission_banner(const core::UiInputs& in, Commands& out) {
  const auto& l = in.device.laser;
  const float h = ImGui::GetFrameHeight() * 1.8f;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x;
  ImGui::GetWindowDrawList()->AddRectFilled(p0, {p0.x + w, p0.y + h}, k_banner_red);
  track_rect("emission_banner", {p0.x, p0.y, p0.x + w, p0.y + h, true, {}});
  const std::string text =
      l.state == core::LaserState::emitting
          ? fmt::format("LASER EMISSION ON, {:.0f} mW at {:.1f} nm", l.actual_power_mw, l.actual_wavelength_nm)
          : fmt::format("LASER EMISSION STARTING ({}), {:.0f} mW at {:.1f} nm",
                        l.state == core::LaserState::warmup ? "warming up" : "enable pending", l.power_setpoint_mw,
                        l.wavelength_setpoint_nm);
  const float ty = p0.y + (h - ImGui::GetFontSize()) / 2;
  ImGui::GetWindowDrawList()->AddText({p0.x + 12, ty}, IM_COL32(255, 255, 255, 255), text.c_str());
  const char* stop_label = "Stop emission";
  const float bw = ImGui::CalcTextSize(stop_label).x + 2 * ImGui::GetStyle().FramePadding.x;
  ImGui::SetCursorScreenPos({p0.x + w - bw - 10, p0.y + (h - ImGui::GetFrameHeight()) / 2});
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4{0.35f, 0.02f, 0.02f, 1.0f});
  if (button(stop_label, "banner/stop")) out.emplace_back(core::cmd::SetEmission{false});
  ImGui::PopStyleColor();
  ImGui::SetCursorScreenPos({p0.x, p0.y + h + ImGui::GetStyle().ItemSpacing.y});
}

void plot_area(UiState& s, const core::UiInputs& in, float reserve_below) {
  for (int u = 0; u < 3; ++u) {
    if (u > 0) ImGui::SameLine();
    const bool available = s.unit_reason[u].empty();
    ImGui::BeginDisabled(!available);
    if (ImGui::RadioButton(k_unit_names[u], static_cast<int>(s.display_unit) == u)) {
      s.display_unit = static_cast<spectra::XUnit>(u);
      s.plot.reset();
    }
    track(fmt::format("plot/unit_{}", u));
    ImGui::EndDisabled();
  }
  for (int u = 0; u < 3; ++u)
    if (!s.unit_reason[u].empty()) {
      ImGui::SameLine();
      ImGui::TextColored(k_amber, "%s: %s", k_unit_names[u], s.unit_reason[u].c_str());
    }
  ImGui::SameLine(0, 20);
  ImGui::Checkbox("raw", &s.show_raw);
  ImGui::SameLine();
  ImGui::Checkbox("dark", &s.show_dark);
  ImGui::SameLine();
  ImGui::Checkbox("baseline", &s.show_baseline);
  ImGui::SameLine();
  ImGui::Checkbox("corrected", &s.show_corrected);
  ImGui::SameLine();
  ImGui::Checkbox("peaks", &s.show_peaks);
  ImGui::SameLine();
  ImGui::Checkbox("PS bands", &s.show_bands);
  ImGui::SameLine();
  if (ImGui::Button("Reset zoom")) s.plot.reset();
  track("plot/reset");

  const auto& d = s.display;
  std::vector<PlotSeries> series;
  if (s.show_raw && !d.y.empty()) series.push_back({"raw", d.x, d.y, IM_COL32(86, 180, 233, 255), 1.5f});
  if (s.show_dark && !d.dark.empty()) series.push_back({"dark", d.x, d.dark, IM_COL32(150, 150, 150, 255), 1.0f});
  if (s.show_baseline && !d.baseline.empty())
    series.push_back({"baseline", d.x, d.baseline, IM_COL32(230, 159, 0, 255), 1.0f});
  if (s.show_corrected && !d.corrected.empty())
    series.push_back({"corrected", d.x, d.corrected, IM_COL32(0, 158, 115, 255), 1.5f});
  static constexpr const char* x_labels[] = {"Pixel", "Wavelength (nm)", "Raman shift (cm⁻¹)"};
  const int u = static_cast<int>(d.unit);
  const PlotAxes axes{x_labels[u], "Intensity (counts)", k_unit_names[u], u == 1 ? 2 : u == 0 ? 0 : 1};
  const std::span<const PlotPeak> peaks =
      s.show_peaks ? std::span<const PlotPeak>(d.peaks) : std::span<const PlotPeak>{};
  const std::span<const PlotBand> bands =
      s.show_bands ? std::span<const PlotBand>(d.bands) : std::span<const PlotBand>{};
  spectrum_plot("##spectrum", s.plot, series, peaks, bands, axes, ImGui::GetContentRegionAvail().x,
                ImGui::GetContentRegionAvail().y - reserve_below);
  if (in.spectrum.sequence == 0) {
    const ImVec2 c{(s.plot.area_x0 + s.plot.area_x1) / 2 - 80, (s.plot.area_y0 + s.plot.area_y1) / 2};
    ImGui::GetWindowDrawList()->AddText(c, IM_COL32(200, 200, 200, 255), "no spectrum yet");
  }
}

void status_bar(const UiState& s, const core::UiInputs& in) {
  const auto& sp = in.device.spectrometer;
  ImGui::Separator();
  ImGui::Text("display %.1f fps | spectra %.1f/s | #%llu | %.1f ms x %d%s | %s", in.display_rate_hz,
              sp.achieved_rate_hz, static_cast<unsigned long long>(in.spectrum.sequence), in.spectrum.integration_ms,
              in.spectrum.accumulations, in.spectrum.dark_subtracted ? " dark-subtracted" : "",
              std::string(in.spectrum.timestamp_utc).c_str());
  ImGui::SameLine();
  ImGui::TextColored(k_grey, " frame %d", s.frames);
}

}  // namespace

std::vector<core::UiCommand> draw_operator_ui(UiState& s, const core::UiInputs& in) {
  Commands out;
  ++s.frames;
  if (s.display.sequence != in.spectrum.sequence || s.display.unit != s.display_unit || s.frames == 1)
    update_display(s, in);
  // STOP from the keyboard, whatever has focus.
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) out.emplace_back(core::cmd::Stop{});

  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos({0, 0});
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("RamanBench", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
  top_bar(in, out);
  if (laser_view(in.device).emitting_or_pending) emission_banner(in, out);

  const float status_h = ImGui::GetFrameHeightWithSpacing() + 4;
  const float body_h = ImGui::GetContentRegionAvail().y - status_h;
  ImGui::BeginChild("controls", {s.left_panel_width, body_h}, true);
  // Tabs keep every panel's widgets on screen at 1280x800 (no docking in 1.86).
  if (ImGui::BeginTabBar("panels")) {
    const bool bench_tab = ImGui::BeginTabItem("Bench");
    track("tab/bench");
    if (bench_tab) {
      if (ImGui::CollapsingHeader("Instruments", ImGuiTreeNodeFlags_DefaultOpen)) instruments_panel(s, in, out);
      if (ImGui::CollapsingHeader("Laser", ImGuiTreeNodeFlags_DefaultOpen)) laser_panel(s, in, out);
      if (ImGui::CollapsingHeader("Acquisition", ImGuiTreeNodeFlags_DefaultOpen)) acquisition_panel(s, in, out);
      ImGui::EndTabItem();
    }
    const bool proc_tab = ImGui::BeginTabItem("Processing");
    track("tab/processing");
    if (proc_tab) {
      processing_panel(s, in, out);
      ImGui::EndTabItem();
    }
    const bool cal_tab = ImGui::BeginTabItem("Calibration");
    track("tab/calibration");
    if (cal_tab) {
      calibration_panel(s, in, out);
      ImGui::EndTabItem();
    }
    const bool batch_tab = ImGui::BeginTabItem("Batch");
    track("tab/batch");
    if (batch_tab) {
      batch_panel(s, in, out);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("main", {0, body_h}, false, ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoScrollbar);
  const float log_h = std::max(90.0f, body_h * 0.18f);
  plot_area(s, in, log_h + ImGui::GetStyle().ItemSpacing.y);
  log_panel(in, log_h);
  ImGui::EndChild();
  status_bar(s, in);
  ImGui::End();
  return out;
}

void apply_operator_style(float scale) {
  ImGui::StyleColorsDark();
  ImGuiStyle& st = ImGui::GetStyle();
  st.WindowRounding = 0;
  st.FrameRounding = 3;
  st.ChildRounding = 2;
  st.WindowBorderSize = 0;
  st.Colors[ImGuiCol_WindowBg] = ImVec4{0.09f, 0.10f, 0.11f, 1.0f};
  st.Colors[ImGuiCol_ChildBg] = ImVec4{0.11f, 0.12f, 0.13f, 1.0f};
  st.ScaleAllSizes(scale);
}

}  // namespace ramanbench::gui
