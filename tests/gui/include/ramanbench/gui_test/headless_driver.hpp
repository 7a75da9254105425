// Deterministic GUI driver without the test engine (docs/gui.md, "Headless tests"): an ImGui context with the
// CPU-built default font atlas and the production style, a scripted mouse and keyboard
// written straight into ImGuiIO each frame (1.86 has no input-event API), widgets found by
// name through an ItemLocator, and an FNV-1a hash of the draw data. With hooks it also runs
// over a real GLFW + GL3 window (render tests): before_new_frame runs the backends' NewFrame,
// after_render renders, reads pixels and swaps.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

#include <imgui.h>

#include "ramanbench/gui/item_locator.hpp"

namespace ramanbench::gui_test {

// GLFW's key codes, so headless and GLFW runs share io.KeyMap.
inline constexpr int k_key_escape = 256;

struct DriverHooks {
  std::function<void()> before_new_frame;  // e.g. ImGui_ImplOpenGL3_NewFrame + ImGui_ImplGlfw_NewFrame
  std::function<void()> after_render;      // e.g. render draw data, glReadPixels, swap
};

class HeadlessDriver {
 public:
  // `frame` draws one frame of UI (between NewFrame and Render). Creates an ImGui context
  // unless one is current (then the host owns it, as in render tests).
  explicit HeadlessDriver(std::function<void()> frame, DriverHooks hooks = {}, ImVec2 display = {1280, 800});
  ~HeadlessDriver();
  HeadlessDriver(const HeadlessDriver&) = delete;
  HeadlessDriver& operator=(const HeadlessDriver&) = delete;

  void frames(int n);
  void move(ImVec2 pos, int frames_n = 1);
  void click(ImVec2 pos, int button = 0);  // 3 frames: move, press, release (1.86 fires on release)
  void double_click(ImVec2 pos);
  void wheel(ImVec2 pos, float notches, bool shift = false);
  void drag(ImVec2 from, ImVec2 to, int button = 0, int steps = 6);
  void press_key(int key);

  // The centre of a tracked widget; an unknown name fails the current test.
  [[nodiscard]] ImVec2 item_center(std::string_view name) const;
  [[nodiscard]] bool has_item(std::string_view name) const;
  [[nodiscard]] gui::ItemRect item_rect(std::string_view name) const;
  [[nodiscard]] bool item_enabled(std::string_view name) const;

  // FNV-1a over the last frame's vertex and index buffers and every command's ClipRect.
  [[nodiscard]] std::uint64_t draw_hash() const { return last_hash_; }
  [[nodiscard]] const gui::ItemLocator& locator() const { return locator_; }

 private:
  void frame();

  std::function<void()> frame_;
  DriverHooks hooks_;
  ImVec2 display_;
  bool owns_context_ = false;
  gui::ItemLocator locator_;
  ImVec2 mouse_{-1000, -1000};
  bool down_[5] = {};
  float wheel_ = 0;
  bool shift_ = false;
  int key_down_ = -1;
  std::uint64_t last_hash_ = 0;
};

std::uint64_t draw_data_hash(const ImDrawData* data);

}  // namespace ramanbench::gui_test
