// Instruments, Laser and Acquisition panels (the Laser panel also shows the power meter's
// reading at the sample). Every edit becomes a command when it finishes
// (IsItemDeactivatedAfterEdit or Enter), so a slider drag sends one command, not sixty.
#include <fmt/format.h>

#include "ui_widgets.hpp"

namespace ramanbench::gui::detail {

namespace {

void connection_line(const char* what, core::Connection c, const std::string& uri, const std::string& model) {
  static constexpr const char* names[] = {"disconnected", "connecting", "connected", "FAILED"};
  const ImVec4 colour = c == core::Connection::connected ? k_green : c == core::Connection::failed ? k_red : k_grey;
  ImGui::Text("%s", what);
  ImGui::SameLine();
  ImGui::TextColored(colour, "%s", names[static_cast<int>(c)]);
  if (!uri.empty()) {
    ImGui::SameLine();
    ImGui::Text("%s  %s", uri.c_str(), model.c_str());
  }
}

// What the Laser panel says of the power meter beside the set-point; empty without a meter.
std::string at_sample_text(const core::PowerMeterStatus& m) {
  if (m.connection == core::Connection::disconnected) return "";
  if (m.connection == core::Connection::connecting) return fmt::format("at sample: connecting to {}", m.uri);
  if (m.connection == core::Connection::failed) return fmt::format("at sample: meter {} FAILED", m.uri);
  if (!m.error.empty()) return fmt::format("at sample: meter error ({})", m.model);
  if (!m.power_at_sample_mw) return fmt::format("at sample: no reading yet ({})", m.model);
  return fmt::format("at sample: {:.2f} mW ({})", *m.power_at_sample_mw, m.model);
}

}  // namespace

// One URI field for both instruments (the bench tells a laser URI from a spectrometer URI),
// the discovery list with a Connect button per entry, and each instrument's state.
void instruments_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  const auto& d = in.device;
  ImGui::SetNextItemWidth(-90);
  const bool enter = input_text("##uri", s.uri, "instruments/uri");
  ImGui::SameLine();
  if (button("Connect", "instruments/connect") || enter) out.emplace_back(core::cmd::Connect{s.uri});
  connection_line("Laser:       ", d.laser.connection, d.laser.uri, d.laser.model);
  connection_line("Spectrometer:", d.spectrometer.connection, d.spectrometer.uri, d.spectrometer.model);
  connection_line("Power meter: ", d.power_meter.connection, d.power_meter.uri, d.power_meter.model);
  track("instruments/power_meter");
  if (d.power_meter.connection == core::Connection::connected) {
    ImGui::SameLine();
    if (d.power_meter.power_at_sample_mw)
      ImGui::Text("%.3f mW at %s", *d.power_meter.power_at_sample_mw, d.power_meter.reading_timestamp_utc.c_str());
    if (!d.power_meter.error.empty()) ImGui::TextColored(k_red, "Power meter: %s", d.power_meter.error.c_str());
  }
  if (d.connection == core::Connection::connected && button("Disconnect all", "instruments/disconnect"))
    out.emplace_back(core::cmd::Disconnect{});
  ImGui::Text("Detector %.1f °C   last contact %.1f s ago", d.spectrometer.detector_temperature_c,
              std::max(0.0, in.now_s - d.last_contact_s));
  if (!d.error.empty()) ImGui::TextColored(k_red, "Error: %s", d.error.c_str());
  if (button("Refresh list", "instruments/refresh")) out.emplace_back(core::cmd::RefreshInstruments{});
  for (std::size_t i = 0; i < in.instruments.size(); ++i) {
    const auto& e = in.instruments[i];
    ImGui::PushID(static_cast<int>(i));
    const std::string id = fmt::format("instruments/entry_{}", i);
    if (button("Connect", id.c_str())) {
      s.uri = e.uri;
      out.emplace_back(core::cmd::Connect{e.uri});
    }
    ImGui::SameLine();
    ImGui::TextColored(k_grey, "%s", e.uri.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %s %s", e.kind.c_str(), e.name.c_str(), e.detail.c_str());
    ImGui::PopID();
  }
}

namespace {

// When a laser connects, edit fields outside its ranges (persisted from another laser, or
// the start-up values) take its set-points; values inside them are the operator's and stay.
void fit_fields_to_laser(UiState& s, const core::LaserStatus& l) {
  if (l.connection != core::Connection::connected) {
    s.laser_fields_fitted = false;
    return;
  }
  if (s.laser_fields_fitted) return;
  s.laser_fields_fitted = true;
  if (l.max_power_mw > 0 && !(s.power_mw >= 0 && static_cast<double>(s.power_mw) <= l.max_power_mw))
    s.power_mw = static_cast<float>(l.power_setpoint_mw);
  if (l.max_wavelength_nm > l.min_wavelength_nm &&
      !(s.wavelength_nm >= l.min_wavelength_nm && s.wavelength_nm <= l.max_wavelength_nm))
    s.wavelength_nm = l.wavelength_setpoint_nm;
}

}  // namespace

void laser_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  const auto& l = in.device.laser;
  const LaserView v = laser_view(in.device);
  indicator("Interlock:", v.interlock_text.c_str(), v.interlock_colour);
  track("laser/interlock");
  indicator("Armed:    ", v.armed_text.c_str(), v.armed_colour);
  track("laser/armed");
  indicator("Emission: ", v.emission_text.c_str(), v.emission_colour);
  track("laser/emission_state");

  fit_fields_to_laser(s, l);
  ImGui::SetNextItemWidth(160);
  ImGui::InputDouble("Wavelength (nm)", &s.wavelength_nm, 0.1, 1.0, "%.3f");
  track("laser/wavelength");
  if (ImGui::IsItemDeactivatedAfterEdit()) out.emplace_back(core::cmd::SetWavelength{s.wavelength_nm});
  ImGui::SetNextItemWidth(160);
  ImGui::SliderFloat("Power (mW)", &s.power_mw, 0.0f, static_cast<float>(l.max_power_mw), "%.1f");
  track("laser/power");
  if (ImGui::IsItemDeactivatedAfterEdit()) out.emplace_back(core::cmd::SetPower{static_cast<double>(s.power_mw)});
  if (const auto at_sample = at_sample_text(in.device.power_meter); !at_sample.empty()) {
    // Beside the set-point when the panel is wide enough, otherwise on the line under it:
    // the reading is never clipped.
    ImGui::SameLine();
    if (ImGui::CalcTextSize(at_sample.c_str()).x > ImGui::GetContentRegionAvail().x) ImGui::NewLine();
    track_text("laser/at_sample", at_sample);
  }
  if (l.connection == core::Connection::connected)
    ImGui::Text("Actual: %.1f mW at %.3f nm   diode %.1f °C  TEC %.1f °C", l.actual_power_mw, l.actual_wavelength_nm,
                l.diode_temperature_c, l.tec_temperature_c);
  else
    ImGui::TextDisabled("Actual: - (no laser connected)");
  if (!l.has_watchdog && l.connection == core::Connection::connected)
    ImGui::TextColored(k_amber, "No device watchdog: only the host lease switches it off");

  if (!l.operator_armed) {
    if (button("Arm", "laser/arm", v.can_arm, v.arm_reason.c_str())) out.emplace_back(core::cmd::Arm{});
  } else if (button("Disarm", "laser/arm")) {
    // Disarming while emitting turns emission off first, explicitly, then disarms.
    if (v.emitting_or_pending) out.emplace_back(core::cmd::SetEmission{false});
    out.emplace_back(core::cmd::Disarm{});
  }
  if (v.emitting_or_pending) {
    if (button("Emission OFF", "laser/emission")) out.emplace_back(core::cmd::SetEmission{false});
  } else if (button("Emission ON", "laser/emission", v.can_emit, v.emit_reason.c_str())) {
    out.emplace_back(core::cmd::SetEmission{true});
  }
}

void acquisition_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  const auto& sp = in.device.spectrometer;
  const bool connected = sp.connection == core::Connection::connected;
  ImGui::SetNextItemWidth(200);
  ImGui::SliderFloat("Integration (ms)", &s.integration_ms, 1.0f, 60000.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
  track("acq/integration");
  if (ImGui::IsItemDeactivatedAfterEdit())
    out.emplace_back(core::cmd::SetIntegration{static_cast<double>(s.integration_ms)});
  ImGui::SetNextItemWidth(200);
  ImGui::SliderInt("Accumulations", &s.accumulations, 1, 100);
  track("acq/accumulations");
  if (ImGui::IsItemDeactivatedAfterEdit()) out.emplace_back(core::cmd::SetAccumulations{s.accumulations});
  bool dark = sp.dark_subtraction;
  ImGui::BeginDisabled(!sp.has_dark && !dark);
  if (ImGui::Checkbox("Subtract dark", &dark)) out.emplace_back(core::cmd::SetDarkSubtraction{dark});
  track("acq/dark");
  ImGui::EndDisabled();
  if (!sp.has_dark && !dark) {
    ImGui::SameLine();
    ImGui::TextColored(k_grey, "(take a dark first)");
  }
  if (button("Take dark", "acq/take_dark", connected, "not connected")) out.emplace_back(core::cmd::TakeDark{});
  ImGui::SameLine();
  if (button("Single", "acq/single", connected && !sp.live)) out.emplace_back(core::cmd::AcquireSingle{});
  ImGui::SameLine();
  if (button(sp.live ? "Stop live" : "Start live", "acq/live", connected))
    out.emplace_back(core::cmd::SetLive{!sp.live});
  ImGui::Text("Device: %.1f ms x %d, %.1f spectra/s%s", sp.integration_ms, sp.accumulations, sp.achieved_rate_hz,
              sp.live ? ", live" : "");
  ImGui::SetNextItemWidth(-70);
  const bool enter = input_text("##save", s.save_path, "acq/save_path");
  ImGui::SameLine();
  if (button("Save", "acq/save", in.spectrum.sequence != 0) || (enter && in.spectrum.sequence != 0))
    out.emplace_back(core::cmd::Save{s.save_path});
}

}  // namespace ramanbench::gui::detail
