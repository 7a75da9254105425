// The spectrometer worker loop: commands between acquisitions, single / live / dark frames,
// dark subtraction, live processing, snapshots, save.
#include "ramanbench/core/bench/spectrometer_worker.hpp"

#include <chrono>
#include <fmt/core.h>

#include "ramanbench/core/bench/spectrum_processing.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"

namespace ramanbench::core::bench {
namespace {

using SteadyClock = std::chrono::steady_clock;
using namespace std::chrono_literals;

instruments::Microseconds to_us(double ms) {
  return std::chrono::duration_cast<instruments::Microseconds>(std::chrono::duration<double, std::milli>(ms));
}

}  // namespace

struct SpectrometerWorker::State {
  std::unique_ptr<instruments::Spectrometer> device;
  std::string uri;
  SpectrometerStatus status;
  ProcessingSettings processing;
  std::vector<double> dark;
  std::shared_ptr<const SpectrumSnapshot> last;
  std::optional<spectra::Spectrum> last_saved_form;  // x in nm, metadata from the device
  bool single_pending = false;
  bool dark_pending = false;
  bool status_dirty = true;
  std::uint64_t sequence = 0;
  double rate_hz = 0;
  SteadyClock::time_point last_acquired{};
  SteadyClock::time_point last_status{};
  SteadyClock::time_point last_temperature{};
  SteadyClock::time_point retry_after{};
};

SpectrometerWorker::SpectrometerWorker(StatusBoard& board, SpectrometerWorkerOptions options)
    : board_(board),
      options_(std::move(options)),
      queue_(options_.queue_capacity),
      thread_([this](std::stop_token st) { run(std::move(st)); }) {}

SpectrometerWorker::~SpectrometerWorker() {
  thread_.request_stop();
  cancel_acquisition();
  if (thread_.joinable()) thread_.join();
}

PushResult SpectrometerWorker::submit(UiCommand command) { return queue_.try_push(std::move(command)); }

void SpectrometerWorker::cancel_acquisition() {
  std::lock_guard lock(acquisition_mutex_);
  acquisition_stop_.request_stop();
}

void SpectrometerWorker::run(std::stop_token stop) {
  State s;
  s.status.integration_ms = options_.integration_ms;
  s.status.accumulations = options_.accumulations;
  s.processing = options_.processing;

  auto warn = [&](const std::string& text) {
    board_.update([&](StatusSnapshot& st) {
      st.device.error = text;
      board_.append_log(st, LogLevel::warning, text);
    });
  };
  auto publish_status = [&] {
    s.status.connection = s.device ? Connection::connected : s.status.connection;
    s.status.uri = s.uri;
    s.status.achieved_rate_hz = s.rate_hz;
    board_.update([&](StatusSnapshot& st) {
      st.device.spectrometer = s.status;
      st.processing = s.processing;
      st.spectra_published = s.sequence;
      if (s.device) st.device.last_contact_s = board_.seconds_since_start();
    });
    s.status_dirty = false;
    s.last_status = SteadyClock::now();
  };
  auto apply_settings = [&] {
    if (!s.device) return;
    if (auto r = s.device->set_integration(to_us(s.status.integration_ms)); !r)
      warn("spectrometer: integration " + fmt::format("{:.1f} ms", s.status.integration_ms) + ": " + r.error().message);
    if (auto r = s.device->set_averaging(s.status.accumulations); !r)
      warn("spectrometer: accumulations " + std::to_string(s.status.accumulations) + ": " + r.error().message);
    s.status.integration_ms = std::chrono::duration<double, std::milli>(s.device->integration()).count();
    s.status.accumulations = s.device->averaging();
  };
  auto disconnect = [&] {
    if (!s.device) return;
    s.device.reset();
    s.status.live = false;
    s.status.has_dark = false;
    s.status.dark_subtraction = false;
    s.status.connection = Connection::disconnected;
    s.dark.clear();
    board_.log(LogLevel::info, "spectrometer " + s.uri + " disconnected");
    s.uri.clear();
  };
  auto save = [&](const std::string& path) {
    if (!s.last_saved_form) return warn("save: no spectrum yet");
    std::string ext = std::filesystem::path(path).extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    const auto format = spectra::parse_file_format(ext);
    if (!format) return warn("save " + path + ": unknown extension '" + ext + "' (csv, jdx, json)");
    if (auto w = spectra::write_spectrum(path, *s.last_saved_form, *format); !w)
      return warn("save: " + w.error().message);
    board_.log(LogLevel::info, "saved spectrum " + std::to_string(s.last->sequence) + " to " + path);
  };

  auto apply = [&](const UiCommand& c) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, cmd::Connect>) {
            disconnect();
            s.status.connection = Connection::connecting;
            s.uri = v.uri;
            publish_status();
            auto dev = options_.open(v.uri, options_.light);
            if (!dev) {
              s.status.connection = Connection::failed;
              warn("spectrometer " + v.uri + ": " + dev.error().message);
              return;
            }
            s.device = std::move(*dev);
            const auto& id = s.device->identity();
            s.status.model = id.vendor + " " + id.model;
            s.status.serial = id.serial;
            apply_settings();
            board_.log(LogLevel::info, fmt::format("spectrometer {} connected: {} {} ({} pixels)", v.uri, id.vendor,
                                                   id.model, s.device->pixel_count()));
          } else if constexpr (std::is_same_v<T, cmd::Disconnect>) {
            disconnect();
          } else if constexpr (std::is_same_v<T, cmd::Stop>) {
            if (s.status.live) board_.log(LogLevel::info, "live stopped (STOP)");
            s.status.live = false;
            s.single_pending = false;
          } else if constexpr (std::is_same_v<T, cmd::SetIntegration>) {
            s.status.integration_ms = v.integration_ms;
            apply_settings();
          } else if constexpr (std::is_same_v<T, cmd::SetAccumulations>) {
            s.status.accumulations = v.count;
            apply_settings();
          } else if constexpr (std::is_same_v<T, cmd::SetDarkSubtraction>) {
            if (v.on && s.dark.empty()) return warn("dark subtraction refused: take a dark first");
            s.status.dark_subtraction = v.on;
          } else if constexpr (std::is_same_v<T, cmd::TakeDark>) {
            if (!s.device) return warn("take dark: no spectrometer connected");
            s.dark_pending = true;
          } else if constexpr (std::is_same_v<T, cmd::AcquireSingle>) {
            if (!s.device) return warn("single: no spectrometer connected");
            s.single_pending = true;
          } else if constexpr (std::is_same_v<T, cmd::SetLive>) {
            if (v.on && !s.device) return warn("live: no spectrometer connected");
            s.status.live = v.on;
            board_.log(LogLevel::info, v.on ? "live started" : "live stopped");
          } else if constexpr (std::is_same_v<T, cmd::Save>) {
            save(v.path);
          } else if constexpr (std::is_same_v<T, cmd::SetProcessing>) {
            s.processing = v.settings;
          }
        },
        c);
    s.status_dirty = true;
  };

  auto drain = [&] {
    while (auto c = queue_.try_pop()) apply(*c);
  };

  while (!stop.stop_requested()) {
    drain();
    const auto now = SteadyClock::now();
    if (s.device && now - s.last_temperature > 1s) {
      s.last_temperature = now;
      if (auto t = s.device->detector_temperature_c()) s.status.detector_temperature_c = *t;
    }
    if (s.status_dirty || now - s.last_status > 250ms) publish_status();
    const bool want = s.status.live || s.single_pending || s.dark_pending;
    if (!s.device || !want || now < s.retry_after) {
      queue_.wait_for(stop, 20ms);
      continue;
    }

    // Read before the exposure, as the batch runner does, so it is the power the frame saw.
    const std::optional<double> at_sample =
        options_.power_at_sample ? options_.power_at_sample() : std::optional<double>{};
    std::stop_token acquisition;
    {
      std::lock_guard lock(acquisition_mutex_);
      acquisition_stop_ = std::stop_source{};
      acquisition = acquisition_stop_.get_token();
    }
    // Either the worker stopping or cancel_acquisition() ends the acquisition.
    std::stop_callback on_stop(stop, [this] { cancel_acquisition(); });
    auto frame = s.device->acquire({}, acquisition);
    if (stop.stop_requested()) break;
    if (!frame) {
      if (frame.error().code != Errc::cancelled) {
        warn("spectrometer " + s.uri + ": " + frame.error().message);
        s.retry_after = SteadyClock::now() + 500ms;  // do not spin on a failing device
        s.single_pending = false;
      }
      continue;
    }
    if (s.dark_pending) {
      s.dark = frame->counts;
      s.dark_pending = false;
      s.status.has_dark = true;
      s.status_dirty = true;
      board_.log(LogLevel::info, fmt::format("dark taken ({:.1f} ms x {})", s.status.integration_ms, frame->averaged));
      continue;
    }
    s.single_pending = false;

    auto snap = std::make_shared<SpectrumSnapshot>();
    snap->sequence = ++s.sequence;
    snap->y = frame->counts;
    const auto n = snap->y.size();
    snap->x.resize(n);
    for (std::size_t i = 0; i < n; ++i) snap->x[i] = static_cast<double>(i);
    if (s.dark.size() == n) {
      snap->dark = s.dark;
      if (s.status.dark_subtraction) {
        for (std::size_t i = 0; i < n; ++i) snap->y[i] -= s.dark[i];
        snap->dark_subtracted = true;
      }
    }
    snap->wavelength_coeffs = s.device->wavelength_coeffs();
    const double laser_nm = options_.light ? options_.light().wavelength_nm : 0.0;
    snap->excitation_nm = laser_nm > 0 ? std::optional<double>(laser_nm) : s.device->excitation_nm();
    snap->integration_ms = std::chrono::duration<double, std::milli>(frame->integration).count();
    snap->accumulations = frame->averaged;
    snap->instrument = s.status.model;
    snap->timestamp_utc = frame->timestamp_utc;
    snap->acquired_s = board_.seconds_since_start();
    snap->power_at_sample_mw = at_sample;
    if (auto p = process_spectrum(*snap, s.processing); !p) warn("processing: " + p.error().message);

    // What Save writes: x in nm, the device's metadata, the counts as shown (dark subtracted or not).
    spectra::Spectrum out = instruments::to_spectrum(*s.device, *frame);
    out.y = snap->y;
    out.meta.excitation_nm = snap->excitation_nm;
    if (snap->dark_subtracted) out.meta.processing.push_back("dark subtracted (stored dark)");
    if (at_sample) out.meta.extra["power_at_sample_mw"] = spectra::format_double(*at_sample);
    s.last_saved_form = std::move(out);

    const auto t = SteadyClock::now();
    if (s.last_acquired != SteadyClock::time_point{}) {
      const double period = std::chrono::duration<double>(t - s.last_acquired).count();
      if (period > 0) s.rate_hz = s.rate_hz == 0 ? 1.0 / period : 0.9 * s.rate_hz + 0.1 / period;
    }
    s.last_acquired = t;
    s.last = snap;
    spectra_.publish(std::move(snap));
    if (options_.notify) options_.notify();
  }
}

}  // namespace ramanbench::core::bench
