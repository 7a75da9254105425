// A GLFW window with an OpenGL 3.3 core context, the Dear ImGui context and its GLFW and GL3
// backends (docs/gui.md, "Window and frame"): per frame new_frame() -> ImGui::NewFrame/UI/Render -> render() ->
// (read_pixels) -> swap(). GLFW and GL stay inside this library's sources.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::platform {

struct WindowOptions {
  int width = 1280, height = 800;
  std::string title = "RamanBench";
  bool vsync = true;
  bool operator_font = true;  // DejaVu Sans at 16 px x content scale; false: built-in font (tests)
  bool scale_style = true;    // style sizes x content scale; false keeps them as the headless tests do
};

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;  // top row first
  [[nodiscard]] const unsigned char* at(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4];
  }
};

class Window {
 public:
  // One-line error when there is no display or no 3.3 context.
  static Result<std::unique_ptr<Window>> create(const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  [[nodiscard]] bool should_close() const;
  void wait_events(double timeout_s);  // glfwWaitEventsTimeout; woken by post_empty_event
  void poll_events();
  void new_frame();                             // GL3 + GLFW backends' NewFrame (not ImGui::NewFrame)
  void render();                                // viewport, clear, draw ImGui's draw data
  [[nodiscard]] RgbaImage read_pixels() const;  // the back buffer: call before swap()
  void swap();
  [[nodiscard]] float content_scale() const { return scale_; }
  [[nodiscard]] const std::string& renderer() const { return renderer_; }  // GL_RENDERER, GL_VERSION
  // Rebuilds the font atlas when the content scale changed (window moved to another monitor).
  void update_content_scale();

 private:
  Window() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  float scale_ = 1;
  std::string renderer_;
  bool operator_font_ = true, scale_style_ = true;
};

// Callable from any thread: wakes a wait_events() (glfwPostEmptyEvent).
void post_empty_event();

// PNG of an image, written atomically.
Result<void> write_png(const std::filesystem::path& path, const RgbaImage& image);

// assets/fonts/DejaVuSans.ttf, then Debian's copy; empty when neither exists.
std::filesystem::path operator_font_path();

}  // namespace ramanbench::platform
