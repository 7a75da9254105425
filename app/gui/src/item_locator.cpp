// track(), track_text(): record item rectangles (and a text item's words) for tests; nothing without an installed locator.
#include "ramanbench/gui/item_locator.hpp"

#include <imgui.h>
#include <imgui_internal.h>

namespace ramanbench::gui {
namespace {
ItemLocator* g_locator = nullptr;  // main thread only, like ImGui itself
}

void set_item_locator(ItemLocator* locator) { g_locator = locator; }
ItemLocator* item_locator() { return g_locator; }

void track(std::string_view name) {
  if (g_locator == nullptr) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const bool disabled = (ImGui::GetCurrentContext()->CurrentItemFlags & ImGuiItemFlags_Disabled) != 0;
  g_locator->record(name, {a.x, a.y, b.x, b.y, !disabled, {}});
}

void track_text(std::string_view name, std::string_view text) {
  ImGui::TextUnformatted(text.data(), text.data() + text.size());
  if (g_locator == nullptr) return;
  track(name);
  if (auto r = g_locator->find(name)) {
    r->text = std::string(text);
    g_locator->record(name, *r);
  }
}

void track_rect(std::string_view name, ItemRect rect) {
  if (g_locator != nullptr) g_locator->record(name, rect);
}

}  // namespace ramanbench::gui
