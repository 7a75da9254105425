// GLFW window, GL 3.3 core context, ImGui context and backends; the operator font.
#include "ramanbench/platform/window.hpp"
#include "ramanbench/base/assets.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <GL/gl.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <string>
#include <imgui.h>

#include "ramanbench/gui/operator_ui.hpp"

namespace ramanbench::platform {
namespace {

// The last GLFW error, folded into our one-line error instead of a second line on stderr.
std::string g_glfw_error;  // main thread only (GLFW reports errors on the calling thread)
void glfw_error(int code, const char* text) { g_glfw_error = "GLFW error " + std::to_string(code) + ": " + text; }
std::string with_glfw_error(std::string message) {
  return g_glfw_error.empty() ? message : message + " (" + g_glfw_error + ")";
}

void load_fonts(float scale, bool operator_font) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  const auto path = operator_font ? operator_font_path() : std::filesystem::path{};
  if (!path.empty()) {
    // Latin-1 (°, µ, ¹, ±), Greek (λ, σ) and super/subscripts (the minus of cm⁻¹).
    static ImVector<ImWchar> ranges;
    if (ranges.empty()) {
      ImFontGlyphRangesBuilder b;
      b.AddRanges(io.Fonts->GetGlyphRangesDefault());
      static const ImWchar extra[] = {0x0370, 0x03FF, 0x2070, 0x209F, 0x2212, 0x2212, 0};
      b.AddRanges(extra);
      b.BuildRanges(&ranges);
    }
    if (io.Fonts->AddFontFromFileTTF(path.c_str(), 16.0f * scale, nullptr, ranges.Data) != nullptr) return;
  }
  io.Fonts->AddFontDefault();
}

}  // namespace

struct Window::Impl {
  GLFWwindow* window = nullptr;
  bool glfw_up = false, imgui_up = false, glfw_backend = false, gl_backend = false;
  ~Impl() {
    if (gl_backend) ImGui_ImplOpenGL3_Shutdown();
    if (glfw_backend) ImGui_ImplGlfw_Shutdown();
    if (imgui_up) ImGui::DestroyContext();
    if (window != nullptr) glfwDestroyWindow(window);
    if (glfw_up) glfwTerminate();
  }
};

std::filesystem::path operator_font_path() {
  std::error_code ec;
  const std::filesystem::path ours = base::assets_dir() / "fonts" / "DejaVuSans.ttf";
  if (std::filesystem::is_regular_file(ours, ec)) return ours;
  const std::filesystem::path debian = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::filesystem::is_regular_file(debian, ec)) return debian;
  return {};
}

Result<std::unique_ptr<Window>> Window::create(const WindowOptions& o) {
  std::unique_ptr<Window> w(new Window());
  w->impl_ = std::make_unique<Impl>();
  auto& im = *w->impl_;
  glfwSetErrorCallback(glfw_error);
  if (glfwInit() == GLFW_FALSE)
    return fail(Errc::unsupported, with_glfw_error("cannot initialise GLFW (no display? set DISPLAY or use xvfb-run)"));
  im.glfw_up = true;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  im.window = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (im.window == nullptr)
    return fail(Errc::unsupported, with_glfw_error("cannot create a window with an OpenGL 3.3 core context"));
  glfwMakeContextCurrent(im.window);
  glfwSwapInterval(o.vsync ? 1 : 0);
  const auto* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* gl_version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  w->renderer_ =
      std::string(gl_renderer != nullptr ? gl_renderer : "?") + ", " + (gl_version != nullptr ? gl_version : "?");
  float sx = 1, sy = 1;
  glfwGetWindowContentScale(im.window, &sx, &sy);
  w->scale_ = sx > 0 ? sx : 1.0f;
  w->operator_font_ = o.operator_font;
  w->scale_style_ = o.scale_style;

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  im.imgui_up = true;
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  gui::apply_operator_style(o.scale_style ? w->scale_ : 1.0f);
  load_fonts(w->scale_, o.operator_font);  // before the first frame: GL3 uploads it in NewFrame
  if (!ImGui_ImplGlfw_InitForOpenGL(im.window, true)) return fail(Errc::unsupported, "ImGui GLFW backend failed");
  im.glfw_backend = true;
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) return fail(Errc::unsupported, "ImGui OpenGL3 backend failed");
  im.gl_backend = true;
  return w;
}

Window::~Window() = default;

bool Window::should_close() const { return glfwWindowShouldClose(impl_->window) != 0; }
void Window::wait_events(double timeout_s) { glfwWaitEventsTimeout(timeout_s); }
void Window::poll_events() { glfwPollEvents(); }

void Window::new_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
}

void Window::update_content_scale() {
  float sx = 1, sy = 1;
  glfwGetWindowContentScale(impl_->window, &sx, &sy);
  if (sx <= 0 || sx == scale_) return;
  scale_ = sx;
  gui::apply_operator_style(scale_style_ ? scale_ : 1.0f);
  load_fonts(scale_, operator_font_);
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  ImGui_ImplOpenGL3_CreateFontsTexture();
}

void Window::render() {
  int w = 0, h = 0;
  glfwGetFramebufferSize(impl_->window, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.09f, 0.10f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

RgbaImage Window::read_pixels() const {
  RgbaImage img;
  glfwGetFramebufferSize(impl_->window, &img.width, &img.height);  // framebuffer, not window: HiDPI
  const std::size_t row = static_cast<std::size_t>(img.width) * 4;
  std::vector<unsigned char> raw(row * static_cast<std::size_t>(img.height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  img.rgba.resize(raw.size());
  for (int y = 0; y < img.height; ++y)  // GL's origin is bottom-left
    std::copy_n(raw.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(img.height - 1 - y)), row,
                img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  return img;
}

void Window::swap() { glfwSwapBuffers(impl_->window); }

void post_empty_event() { glfwPostEmptyEvent(); }

}  // namespace ramanbench::platform
