// Shared helpers of the operator screens (private to app/gui).
#pragma once

#include <imgui.h>
#include <string>
#include <vector>

#include "ramanbench/core/ui_model.hpp"
#include "ramanbench/gui/item_locator.hpp"
#include "ramanbench/gui/operator_ui.hpp"

namespace ramanbench::gui::detail {

using Commands = std::vector<core::UiCommand>;

inline const ImVec4 k_red{0.85f, 0.10f, 0.10f, 1.0f};
inline const ImVec4 k_amber{0.95f, 0.65f, 0.10f, 1.0f};
inline const ImVec4 k_green{0.30f, 0.80f, 0.40f, 1.0f};
inline const ImVec4 k_grey{0.60f, 0.62f, 0.66f, 1.0f};
inline constexpr ImU32 k_banner_red = IM_COL32(200, 16, 16, 255);

// A button that is tracked by name and reports a click; disabled with its reason shown
// next to it (not only on hover), as docs/gui.md, "Laser indicators and the emission banner" asks.
bool button(const char* label, const char* track_name, bool enabled = true, const char* reason = nullptr,
            ImVec2 size = {0, 0});
bool input_text(const char* label, std::string& value, const char* track_name);
void indicator(const char* title, const char* value, const ImVec4& colour);

struct LaserView {
  bool emitting_or_pending = false;  // WARMUP, EMITTING or an enable pending: banner shown
  bool can_arm = false, can_emit = false;
  std::string arm_reason, emit_reason;
  std::string interlock_text, armed_text, emission_text;
  ImVec4 interlock_colour, armed_colour, emission_colour;
};
LaserView laser_view(const core::DeviceStatus& d);

void instruments_panel(UiState& s, const core::UiInputs& in, Commands& out);
void laser_panel(UiState& s, const core::UiInputs& in, Commands& out);
void acquisition_panel(UiState& s, const core::UiInputs& in, Commands& out);
void processing_panel(UiState& s, const core::UiInputs& in, Commands& out);
void calibration_panel(UiState& s, const core::UiInputs& in, Commands& out);
void batch_panel(UiState& s, const core::UiInputs& in, Commands& out);
void log_panel(const core::UiInputs& in, float height);

}  // namespace ramanbench::gui::detail
