// The spectrometer worker: commands between acquisitions, single / live / dark frames, dark
// subtraction, live processing, snapshots, save (spectrometer_worker.hpp).
#include "ramanbench/core/bench/spectrometer_worker.hpp"

#include <fmt/core.h>

#include "ramanbench/core/bench/spectrum_processing.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::core::bench {
namespace {

using SteadyClock = std::chrono::steady_clock;
using namespace std::chrono_literals;

}  // namespace

SpectrometerWorker::SpectrometerWorker(StatusBoard& board, SpectrometerWorkerOptions options)
    : board_(board), options_(std::move(options)), worker_(options_.queue_capacity, TakeOrder::fifo) {
  status_.integration_ms = options_.integration_ms;
  status_.accumulations = options_.accumulations;
  processing_ = options_.processing;
  worker_.start(*this);
}

SpectrometerWorker::~SpectrometerWorker() { worker_.stop(); }  // the stop token cancels the acquisition

void SpectrometerWorker::cancel_acquisition() {
  std::lock_guard lock(acquisition_mutex_);
  acquisition_stop_.request_stop();
}

void SpectrometerWorker::handle(UiCommand& c) {
  std::visit([this](const auto& v) { on(v); }, c);
  status_dirty_ = true;
}

void SpectrometerWorker::warn(const std::string& text) {
  board_.update([&](StatusSnapshot& st) {
    st.device.error = text;
    board_.append_log(st, LogLevel::warning, text);
  });
}

void SpectrometerWorker::publish_status() {
  status_.connection = device_ ? Connection::connected : status_.connection;
  status_.uri = uri_;
  status_.achieved_rate_hz = rate_hz_;
  board_.update([&](StatusSnapshot& st) {
    st.device.spectrometer = status_;
    st.processing = processing_;
    st.spectra_published = sequence_;
    if (device_) st.device.last_contact_s = board_.seconds_since_start();
  });
  status_dirty_ = false;
  last_status_ = SteadyClock::now();
}

void SpectrometerWorker::apply_settings() {
  if (!device_) return;
  if (auto r = device_->set_integration(base::microseconds_from_ms(status_.integration_ms)); !r)
    warn("spectrometer: integration " + fmt::format("{:.1f} ms", status_.integration_ms) + ": " + r.error().message);
  if (auto r = device_->set_averaging(status_.accumulations); !r)
    warn("spectrometer: accumulations " + std::to_string(status_.accumulations) + ": " + r.error().message);
  status_.integration_ms = base::to_ms(device_->integration());
  status_.accumulations = device_->averaging();
}

void SpectrometerWorker::disconnect() {
  if (!device_) return;
  device_.reset();
  status_.live = false;
  status_.has_dark = false;
  status_.dark_subtraction = false;
  status_.connection = Connection::disconnected;
  dark_.clear();
  board_.log(LogLevel::info, "spectrometer " + uri_ + " disconnected");
  uri_.clear();
}

void SpectrometerWorker::save(const std::string& path) {
  if (!last_saved_form_) return warn("save: no spectrum yet");
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  const auto format = spectra::parse_file_format(ext);
  if (!format) return warn("save " + path + ": unknown extension '" + ext + "' (csv, jdx, json)");
  if (auto w = spectra::write_spectrum(path, *last_saved_form_, *format); !w) return warn("save: " + w.error().message);
  board_.log(LogLevel::info, "saved spectrum " + std::to_string(last_->sequence) + " to " + path);
}

void SpectrometerWorker::on(const cmd::Connect& c) {
  disconnect();
  status_.connection = Connection::connecting;
  uri_ = c.uri;
  publish_status();
  auto dev = options_.open(c.uri, options_.light);
  if (!dev) {
    status_.connection = Connection::failed;
    warn("spectrometer " + c.uri + ": " + dev.error().message);
    return;
  }
  device_ = std::move(*dev);
  const auto& id = device_->identity();
  status_.model = id.vendor + " " + id.model;
  status_.serial = id.serial;
  apply_settings();
  board_.log(LogLevel::info, fmt::format("spectrometer {} connected: {} {} ({} pixels)", c.uri, id.vendor, id.model,
                                         device_->pixel_count()));
}

void SpectrometerWorker::on(const cmd::Stop&) {
  if (status_.live) board_.log(LogLevel::info, "live stopped (STOP)");
  status_.live = false;
  single_pending_ = false;
}

void SpectrometerWorker::on(const cmd::SetIntegration& c) {
  status_.integration_ms = c.integration_ms;
  apply_settings();
}

void SpectrometerWorker::on(const cmd::SetAccumulations& c) {
  status_.accumulations = c.count;
  apply_settings();
}

void SpectrometerWorker::on(const cmd::SetDarkSubtraction& c) {
  if (c.on && dark_.empty()) return warn("dark subtraction refused: take a dark first");
  status_.dark_subtraction = c.on;
}

void SpectrometerWorker::on(const cmd::TakeDark&) {
  if (!device_) return warn("take dark: no spectrometer connected");
  dark_pending_ = true;
}

void SpectrometerWorker::on(const cmd::AcquireSingle&) {
  if (!device_) return warn("single: no spectrometer connected");
  single_pending_ = true;
}

void SpectrometerWorker::on(const cmd::SetLive& c) {
  if (c.on && !device_) return warn("live: no spectrometer connected");
  status_.live = c.on;
  board_.log(LogLevel::info, c.on ? "live started" : "live stopped");
}

std::chrono::milliseconds SpectrometerWorker::step(std::stop_token stop) {
  const auto now = SteadyClock::now();
  if (device_ && now - last_temperature_ > 1s) {
    last_temperature_ = now;
    if (auto t = device_->detector_temperature_c()) status_.detector_temperature_c = *t;
  }
  if (status_dirty_ || now - last_status_ > 250ms) publish_status();
  const bool want = status_.live || single_pending_ || dark_pending_;
  if (!device_ || !want || now < retry_after_) return 20ms;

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
  auto frame = device_->acquire({}, acquisition);
  if (stop.stop_requested()) return 0ms;
  if (!frame) {
    if (frame.error().code != Errc::cancelled) {
      warn("spectrometer " + uri_ + ": " + frame.error().message);
      retry_after_ = SteadyClock::now() + 500ms;  // do not spin on a failing device
      single_pending_ = false;
    }
    return 0ms;
  }
  if (dark_pending_) {
    dark_ = frame->counts;
    dark_pending_ = false;
    status_.has_dark = true;
    status_dirty_ = true;
    board_.log(LogLevel::info, fmt::format("dark taken ({:.1f} ms x {})", status_.integration_ms, frame->averaged));
    return 0ms;
  }
  single_pending_ = false;
  keep_frame(*frame, at_sample);
  return 0ms;
}

void SpectrometerWorker::keep_frame(const instruments::SpectrumFrame& frame, std::optional<double> at_sample) {
  auto snap = std::make_shared<SpectrumSnapshot>();
  snap->sequence = ++sequence_;
  snap->y = frame.counts;
  const auto n = snap->y.size();
  snap->x.resize(n);
  for (std::size_t i = 0; i < n; ++i) snap->x[i] = static_cast<double>(i);
  if (dark_.size() == n) {
    snap->dark = dark_;
    if (status_.dark_subtraction) {
      for (std::size_t i = 0; i < n; ++i) snap->y[i] -= dark_[i];
      snap->dark_subtracted = true;
    }
  }
  snap->wavelength_coeffs = device_->wavelength_coeffs();
  const double laser_nm = options_.light ? options_.light().wavelength_nm : 0.0;
  snap->excitation_nm = laser_nm > 0 ? std::optional<double>(laser_nm) : device_->excitation_nm();
  snap->integration_ms = base::to_ms(frame.integration);
  snap->accumulations = frame.averaged;
  snap->instrument = status_.model;
  snap->timestamp_utc = frame.timestamp_utc;
  snap->acquired_s = board_.seconds_since_start();
  snap->power_at_sample_mw = at_sample;
  if (auto p = process_spectrum(*snap, processing_); !p) warn("processing: " + p.error().message);

  // What Save writes: x in nm, the device's metadata, the counts as shown (dark subtracted or not).
  spectra::Spectrum out = instruments::to_spectrum(*device_, frame);
  out.y = snap->y;
  out.meta.excitation_nm = snap->excitation_nm;
  if (snap->dark_subtracted) out.meta.processing.push_back("dark subtracted (stored dark)");
  if (at_sample) out.meta.extra["power_at_sample_mw"] = spectra::format_double(*at_sample);
  last_saved_form_ = std::move(out);

  const auto t = SteadyClock::now();
  if (last_acquired_ != SteadyClock::time_point{}) {
    const double period = std::chrono::duration<double>(t - last_acquired_).count();
    if (period > 0) rate_hz_ = rate_hz_ == 0 ? 1.0 / period : 0.9 * rate_hz_ + 0.1 / period;
  }
  last_acquired_ = t;
  last_ = snap;
  spectra_.publish(std::move(snap));
  if (options_.notify) options_.notify();
}

}  // namespace ramanbench::core::bench
