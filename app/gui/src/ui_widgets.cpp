// Buttons, text fields and indicators shared by the panels, and the laser's three
// indicators derived from the device status (interlock, armed, emission kept apart).
#include "ui_widgets.hpp"

#include <fmt/format.h>
#include <imgui_stdlib.h>

namespace ramanbench::gui::detail {

bool button(const char* label, const char* track_name, bool enabled, const char* reason, ImVec2 size) {
  ImGui::BeginDisabled(!enabled);
  const bool clicked = ImGui::Button(label, size);
  track(track_name);
  ImGui::EndDisabled();
  if (!enabled && reason != nullptr && *reason != '\0') {
    ImGui::SameLine();
    ImGui::TextColored(k_amber, "%s", reason);
  }
  return clicked && enabled;
}

bool input_text(const char* label, std::string& value, const char* track_name) {
  const bool done = ImGui::InputText(label, &value, ImGuiInputTextFlags_EnterReturnsTrue);
  track(track_name);
  return done;
}

void indicator(const char* title, const char* value, const ImVec4& colour) {
  ImGui::TextUnformatted(title);
  ImGui::SameLine();
  ImGui::TextColored(colour, "%s", value);
}

LaserView laser_view(const core::DeviceStatus& d) {
  using core::InterlockState;
  using core::LaserState;
  const auto& l = d.laser;
  LaserView v;
  const bool connected = l.connection == core::Connection::connected;
  switch (l.interlock) {
    case InterlockState::closed:
      v.interlock_text = "CLOSED";
      v.interlock_colour = k_green;
      break;
    case InterlockState::open:
      v.interlock_text = "OPEN";
      v.interlock_colour = k_amber;
      break;
    case InterlockState::not_readable:
      v.interlock_text = "NOT READABLE";
      v.interlock_colour = k_amber;
      break;
  }
  const bool laser_armed =
      l.state == LaserState::armed || l.state == LaserState::warmup || l.state == LaserState::emitting;
  if (l.operator_armed && laser_armed) {
    v.armed_text = "ARMED";
    v.armed_colour = k_amber;
  } else if (l.operator_armed) {
    v.armed_text = "operator armed, laser not ARMED";
    v.armed_colour = k_amber;
  } else {
    v.armed_text = laser_armed ? "laser ARMED, operator has not armed" : "NOT ARMED";
    v.armed_colour = k_grey;
  }
  switch (l.state) {
    case LaserState::off:
    case LaserState::armed:
      v.emission_text = l.enable_pending ? "ENABLE PENDING" : "OFF";
      v.emission_colour = k_grey;
      break;
    case LaserState::warmup:
      v.emission_text = "WARMING UP";
      v.emission_colour = k_red;
      break;
    case LaserState::emitting:
      v.emission_text = fmt::format("EMITTING at {:.0f} mW", l.actual_power_mw);
      v.emission_colour = k_red;
      break;
    case LaserState::fault:
      v.emission_text = "FAULT " + l.fault_text;
      v.emission_colour = k_red;
      break;
    case LaserState::unknown:
      v.emission_text = "UNKNOWN (state not read)";
      v.emission_colour = k_amber;
      break;
  }
  v.emitting_or_pending = l.state == LaserState::warmup || l.state == LaserState::emitting || l.enable_pending;
  if (!connected)
    v.arm_reason = "not connected";
  else if (l.interlock == InterlockState::open)
    v.arm_reason = "Interlock open";
  else if (l.interlock == InterlockState::not_readable)
    v.arm_reason = "Interlock not readable";
  else if (l.state == LaserState::unknown)
    v.arm_reason = "Laser state not read";
  // A fault does not block Arm: arming clears the latched faults whose cause is gone.
  v.can_arm = v.arm_reason.empty();
  if (!connected)
    v.emit_reason = "not connected";
  else if (l.interlock == InterlockState::open)
    v.emit_reason = "Interlock open";
  else if (l.interlock == InterlockState::not_readable)
    v.emit_reason = "Interlock not readable";
  else if (l.state == LaserState::fault)
    v.emit_reason = "Laser fault";
  else if (l.state == LaserState::unknown)
    v.emit_reason = "Laser state not read";
  else if (!l.operator_armed || l.state == LaserState::off)
    v.emit_reason = "Not armed: arm first";
  v.can_emit = v.emit_reason.empty();
  return v;
}

void log_panel(const core::UiInputs& in, float height) {
  ImGui::BeginChild("log", {0, height}, true);
  track("log");
  for (const auto& line : in.log) {
    const ImVec4 c = line.level == core::LogLevel::error     ? k_red
                     : line.level == core::LogLevel::warning ? k_amber
                                                             : ImVec4{0.85f, 0.86f, 0.88f, 1.0f};
    ImGui::TextColored(k_grey, "%8.2f", line.time_s);
    ImGui::SameLine();
    ImGui::TextColored(c, "%s", line.text.c_str());
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 1) ImGui::SetScrollHereY(1.0f);  // follow new lines
  ImGui::EndChild();
}

}  // namespace ramanbench::gui::detail
