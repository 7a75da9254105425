// The frame loop of `ramanbench gui`: wait for events (or a worker's wake-up) at most 1/60 s,
// copy the latest snapshots once, draw the operator UI, render, hand the commands to the
// bench with try-push. Nothing here waits on a device.
#include "ramanbench/platform/gui_app.hpp"
#include "ramanbench/base/assets.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/core.h>
#include <imgui.h>
#include <thread>
#include <time.h>

#include "ramanbench/core/bench/device_bench.hpp"
#include "ramanbench/platform/settings.hpp"
#include "ramanbench/platform/window.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::platform {
namespace {

// CPU time of the calling thread: on a loaded machine wall time says little about our cost.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

int run_gui(const GuiOptions& o) {
  using Clock = std::chrono::steady_clock;
  auto win = Window::create({1280, 800, "RamanBench", o.frames == 0, true, true});
  if (!win) {
    fmt::print(stderr, "ramanbench gui: error: {}\n", win.error().message);
    return 1;
  }
  Window& w = **win;
  gui::UiState state;
  const auto settings_path = o.settings.empty() ? default_settings_path() : o.settings;
  if (auto r = load_settings(settings_path, state); !r)
    fmt::print(stderr, "ramanbench gui: warning: {} (defaults used)\n", r.error().message);

  const std::filesystem::path& assets = base::assets_dir();
  core::bench::DeviceBenchOptions bo;
  bo.laser_uri = !o.laser_uri.empty() ? o.laser_uri : o.sim ? "sim:laser" : "";
  bo.spectrometer_uri = !o.spectrometer_uri.empty() ? o.spectrometer_uri
                        : o.sim                     ? "sim:wasatch-785?sample=polystyrene"
                                                    : "";
  bo.power_meter_uri = !o.power_meter_uri.empty() ? o.power_meter_uri
                       : o.sim                    ? "sim:power-meter?coupling=0.5&noise_mw=0.05"
                                                  : "";
  bo.profile_dir = assets / "devices";
  bo.reference_standards_json = assets / "calibration" / "reference_standards.json";
  bo.integration_ms = std::clamp(static_cast<double>(state.integration_ms), 1.0, 60000.0);
  bo.accumulations = std::max(state.accumulations, 1);
  bo.processing = state.processing;
  bo.reference_bands = core::bench::polystyrene_bands(assets / "calibration" / "reference_standards.json");
  bo.notify = post_empty_event;  // wake the frame loop from the worker threads
  core::bench::DeviceBench bench(bo);
  if (!bo.spectrometer_uri.empty() && o.sim) bench.submit(core::cmd::SetLive{true});
  // --sim-emission: power, arm, and emission once the laser reports ARMED (never before).
  bool emission_sent = !o.sim_emission;
  if (o.sim_emission) {
    bench.submit(core::cmd::SetPower{static_cast<double>(state.power_mw)});
    bench.submit(core::cmd::Arm{});
  }

  const auto t0 = Clock::now();
  auto last = t0;
  double fps = 0, work_ms_sum = 0, work_ms_max = 0, ui_ms_sum = 0, ui_cpu_ms_sum = 0, gl_ms_sum = 0, swap_ms_sum = 0;
  std::uint64_t last_seq = 0, distinct_shown = 0;
  int frame = 0;
  const auto period = std::chrono::duration<double>(1.0 / 60.0);
  auto next = t0;
  while (!w.should_close() && (o.frames <= 0 || frame < o.frames)) {
    if (o.frames > 0) {
      // Paced like a 60 Hz display so a --frames run shows what an operator would see.
      next += std::chrono::duration_cast<Clock::duration>(period);
      for (auto now = Clock::now(); now < next; now = Clock::now())
        w.wait_events(std::chrono::duration<double>(next - now).count());
    } else {
      w.wait_events(1.0 / 60.0);
    }
    const auto start = Clock::now();
    bench.renew_lease();  // the laser stays on only while frames keep coming
    w.update_content_scale();
    const auto spectrum = bench.latest_spectrum();  // copied once; the frame uses this snapshot
    const auto status = bench.latest_status();
    if (!emission_sent && status && status->device.laser.operator_armed &&
        status->device.laser.state == core::LaserState::armed) {
      bench.submit(core::cmd::SetEmission{true});
      emission_sent = true;
    }
    auto in = core::make_ui_inputs(spectrum.get(), status.get(), std::chrono::duration<double>(start - t0).count());
    const double dt = std::chrono::duration<double>(start - last).count();
    last = start;
    if (dt > 0) fps = fps == 0 ? 1.0 / dt : 0.95 * fps + 0.05 / dt;
    in.display_rate_hz = fps;
    if (spectrum && spectrum->sequence != last_seq) {
      last_seq = spectrum->sequence;
      ++distinct_shown;
    }
    w.new_frame();
    const auto ui_start = Clock::now();
    const double cpu0 = thread_cpu_ms();
    ImGui::NewFrame();
    auto commands = gui::draw_operator_ui(state, in);
    ImGui::Render();
    ui_cpu_ms_sum += thread_cpu_ms() - cpu0;
    const auto gl_start = Clock::now();
    ui_ms_sum += base::to_ms(gl_start - ui_start);
    w.render();
    ++frame;
    const bool last_frame = o.frames > 0 && frame == o.frames;
    if (last_frame && !o.screenshot.empty()) {
      if (auto r = write_png(o.screenshot, w.read_pixels()); !r) {
        fmt::print(stderr, "ramanbench gui: error: {}\n", r.error().message);
        return 1;
      }
    }
    const auto swap_start = Clock::now();
    w.swap();
    swap_ms_sum += base::to_ms(Clock::now() - swap_start);
    gl_ms_sum += base::to_ms(Clock::now() - gl_start);
    for (auto& c : commands)
      if (bench.submit(std::move(c)) == core::PushResult::dropped_full)
        fmt::print(stderr, "ramanbench gui: warning: command queue full, a command was dropped\n");
    const double work_ms = base::to_ms(Clock::now() - start);
    work_ms_sum += work_ms;
    work_ms_max = std::max(work_ms_max, work_ms);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (o.frames > 0)
    fmt::print(
        "ramanbench gui: {} frames in {:.2f} s ({:.1f} frames/s), frame work mean {:.2f} ms max {:.2f} ms, "
        "(UI {:.2f} ms wall / {:.2f} ms CPU, GL render+swap {:.2f} ms of which swap {:.2f} ms; {}), "
        "{} spectra published by the bench, {} distinct shown{}\n",
        frame, total_s, frame / total_s, work_ms_sum / std::max(frame, 1), work_ms_max, ui_ms_sum / std::max(frame, 1),
        ui_cpu_ms_sum / std::max(frame, 1), gl_ms_sum / std::max(frame, 1), swap_ms_sum / std::max(frame, 1),
        w.renderer(), bench.spectra_published(), distinct_shown,
        o.screenshot.empty() ? "" : ", screenshot " + o.screenshot.string());
  if (auto r = save_settings(settings_path, state); !r)
    fmt::print(stderr, "ramanbench gui: warning: settings not saved: {}\n", r.error().message);
  return 0;
}

}  // namespace ramanbench::platform
