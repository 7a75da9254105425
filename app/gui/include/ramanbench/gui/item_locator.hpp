// Widgets found by name: after each widget of interest the UI calls track("laser/arm"),
// which records the item's screen rectangle into the installed ItemLocator. Tests install
// one and click at item_center("laser/arm"); production installs none, so track() is a no-op.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace ramanbench::gui {

struct ItemRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool enabled = true;
  std::string text;  // what a tracked text item shows (track_text), empty otherwise
  [[nodiscard]] float cx() const { return (x0 + x1) / 2; }
  [[nodiscard]] float cy() const { return (y0 + y1) / 2; }
};

class ItemLocator {
 public:
  void record(std::string_view name, ItemRect rect) { items_[std::string(name)] = rect; }
  [[nodiscard]] std::optional<ItemRect> find(std::string_view name) const {
    auto it = items_.find(std::string(name));
    if (it == items_.end()) return std::nullopt;
    return it->second;
  }
  void clear() { items_.clear(); }
  [[nodiscard]] const std::map<std::string, ItemRect>& items() const { return items_; }

 private:
  std::map<std::string, ItemRect> items_;
};

void set_item_locator(ItemLocator* locator);  // nullptr uninstalls
ItemLocator* item_locator();

// Records the last ImGui item under `name` (needs an ImGui frame in progress).
void track(std::string_view name);
// Draws `text` as one line and records it under `name` with what it says, so a test can
// read the line the operator sees (e.g. "laser/at_sample").
void track_text(std::string_view name, std::string_view text);
// Records an explicit rectangle (regions drawn on the draw list, e.g. "emission_banner").
void track_rect(std::string_view name, ItemRect rect);

}  // namespace ramanbench::gui
