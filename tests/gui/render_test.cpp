// Render tests under Xvfb (Mesa llvmpipe): the headless driver hooked into a real GLFW +
// OpenGL 3.3 window. Semantic pixel checks in named regions (no golden images): the raw
// series colour inside the `plot` rect and the banner red inside `emission_banner`; and the
// same script hashes the same draw data headless and under GLFW + GL3. PNGs go to
// UI_ARTIFACT_DIR. Skipped without DISPLAY.
#include <gtest/gtest.h>

#include "ramanbench/test_support.hpp"
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "ramanbench/gui/operator_ui.hpp"
#include "ramanbench/gui_test/headless_driver.hpp"
#include "ramanbench/platform/window.hpp"

namespace core = ramanbench::core;
namespace gui = ramanbench::gui;
namespace platform = ramanbench::platform;
using ramanbench::gui_test::DriverHooks;
using ramanbench::gui_test::HeadlessDriver;

namespace {

struct Scene {
  core::SpectrumSnapshot spectrum;
  core::StatusSnapshot status;
  gui::UiState state;
  Scene() {
    const std::size_t n = 1024;
    spectrum.sequence = 7;
    spectrum.x.resize(n);
    spectrum.y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      spectrum.x[i] = static_cast<double>(i);
      const double d = (static_cast<double>(i) - 420) / 3.0;
      spectrum.y[i] = 200 + 150 * std::sin(static_cast<double>(i) * 0.02) + 3000 / (1 + d * d);
    }
    spectrum.wavelength_coeffs = {795.0, 0.25, -1.0e-5};
    spectrum.excitation_nm = 785;
    spectrum.peaks = {{420, 3200, {}}};
    status.device.connection = core::Connection::connected;
    status.device.laser.connection = core::Connection::connected;
    status.device.spectrometer.connection = core::Connection::connected;
    status.device.laser.interlock = core::InterlockState::closed;
    status.device.laser.state = core::LaserState::emitting;
    status.device.laser.operator_armed = true;
    status.device.laser.actual_power_mw = 450;
    state.show_baseline = state.show_corrected = false;  // only the raw series in the plot
  }
  void frame() { (void)gui::draw_operator_ui(state, core::make_ui_inputs(&spectrum, &status, 0)); }
};

bool near(const unsigned char* p, int r, int g, int b, int tol) {
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

long count_near(const platform::RgbaImage& img, gui::ItemRect r, int cr, int cg, int cb, int tol) {
  long n = 0;
  for (int y = std::max(0, int(r.y0)); y < std::min(img.height, int(r.y1)); ++y)
    for (int x = std::max(0, int(r.x0)); x < std::min(img.width, int(r.x1)); ++x)
      n += near(img.at(x, y), cr, cg, cb, tol);
  return n;
}

std::filesystem::path artifact(const char* name) {
  const char* dir = std::getenv("UI_ARTIFACT_DIR");
  const std::filesystem::path d = dir != nullptr ? dir : ".";
  std::filesystem::create_directories(d);
  return d / name;
}

std::unique_ptr<platform::Window> open_window() {
  auto w = platform::Window::create({1280, 800, "RamanBench render test", false, false, false});
  if (!w) {
    ADD_FAILURE() << w.error().message;
    return nullptr;
  }
  return std::move(*w);
}

}  // namespace

TEST(Render, PlotShowsTheSeriesColourAndTheBannerIsRed) {
  if (std::getenv("DISPLAY") == nullptr) RAMANBENCH_MISSING("an X display (run under xvfb-run)");
  auto win = open_window();
  ASSERT_TRUE(win);
  Scene scene;
  platform::RgbaImage img;
  bool capture = false;
  HeadlessDriver driver([&] { scene.frame(); }, DriverHooks{[&] { win->new_frame(); },
                                                            [&] {
                                                              win->render();
                                                              if (capture) img = win->read_pixels();
                                                              win->swap();
                                                            }});
  driver.frames(3);
  capture = true;
  driver.frames(1);
  ASSERT_GT(img.width, 0);
  ASSERT_TRUE(platform::write_png(artifact("render_emitting.png"), img));
  const auto plot = driver.item_rect("plot");
  const long series_px = count_near(img, plot, 86, 180, 233, 35);
  EXPECT_GT(series_px, 300) << "raw series colour pixels in the plot rect";
  const auto banner = driver.item_rect("emission_banner");
  const long area = long(banner.x1 - banner.x0) * long(banner.y1 - banner.y0);
  const long red_px = count_near(img, banner, 200, 16, 16, 35);
  EXPECT_GT(red_px, area / 2) << "banner red pixels: " << red_px << " of " << area;
  EXPECT_EQ(count_near(img, plot, 200, 16, 16, 20), 0) << "no hazard red inside the plot";
  // Not emitting: no banner, and its rectangle area shows no red.
  scene.status.device.laser.state = core::LaserState::armed;
  driver.frames(1);
  EXPECT_FALSE(driver.has_item("emission_banner"));
  EXPECT_EQ(count_near(img = win->read_pixels(), banner, 200, 16, 16, 20), 0);
  ASSERT_TRUE(platform::write_png(artifact("render_armed.png"), img));
}

TEST(Render, DrawDataHashIsTheSameHeadlessAndUnderGlfwGl3) {
  if (std::getenv("DISPLAY") == nullptr) RAMANBENCH_MISSING("an X display (run under xvfb-run)");
  auto script = [](HeadlessDriver& d) {
    std::vector<std::uint64_t> h;
    d.frames(3);
    h.push_back(d.draw_hash());
    const ImVec2 c = d.item_center("plot");
    d.wheel(c, 2);
    h.push_back(d.draw_hash());
    d.drag(c, {c.x + 80, c.y});
    h.push_back(d.draw_hash());
    d.move({c.x - 50, c.y + 20}, 2);  // crosshair and readout
    h.push_back(d.draw_hash());
    d.click(d.item_center("laser/arm"));
    h.push_back(d.draw_hash());
    return h;
  };
  std::vector<std::uint64_t> rendered, headless;
  {
    auto win = open_window();
    ASSERT_TRUE(win);
    Scene scene;
    HeadlessDriver driver([&] { scene.frame(); }, DriverHooks{[&] { win->new_frame(); },
                                                              [&] {
                                                                win->render();
                                                                win->swap();
                                                              }});
    rendered = script(driver);
  }
  {
    Scene scene;
    HeadlessDriver driver([&] { scene.frame(); });
    headless = script(driver);
  }
  EXPECT_EQ(rendered, headless);
}
