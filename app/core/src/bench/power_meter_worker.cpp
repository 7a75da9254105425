// The power meter worker loop: Connect / Disconnect between readings, one read_power() per
// turn (the driver paces it), the calibration word kept on the laser's wavelength, errors as
// one line in the status, a reconnect after repeated failures.
#include "ramanbench/core/bench/power_meter_worker.hpp"

#include <chrono>
#include <cmath>
#include <fmt/core.h>

namespace ramanbench::core::bench {
namespace {

using SteadyClock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Consecutive failed reads after which the worker opens the device again (an unplug).
constexpr int k_failures_before_reconnect = 3;
// The calibration word is whole nm: a smaller change of the laser does not need a write.
constexpr double k_wavelength_step_nm = 0.5;

}  // namespace

Result<std::unique_ptr<instruments::PowerMeter>> open_bench_power_meter(std::string_view uri,
                                                                        instruments::LaserIlluminationFn light) {
  instruments::PowerMeterOpenOptions o;
  o.laser = std::move(light);
  return instruments::open_power_meter(uri, o);
}

PowerMeterWorker::PowerMeterWorker(StatusBoard& board, PowerMeterWorkerOptions options)
    : board_(board), options_(std::move(options)), worker_(options_.queue_capacity, TakeOrder::fifo) {
  worker_.start(*this);
}

PowerMeterWorker::~PowerMeterWorker() { worker_.stop(); }

std::optional<double> PowerMeterWorker::power_at_sample_mw(SteadyClock::duration max_age) const {
  const auto p = latest_.load();
  if (!p || SteadyClock::now() - p->at > max_age) return std::nullopt;
  return p->power_mw;
}

void PowerMeterWorker::publish() {
  status_.uri = uri_;
  board_.update([&](StatusSnapshot& st) { st.device.power_meter = status_; });
}

void PowerMeterWorker::error(const std::string& text) {
  status_.error = text;
  const bool repeated = text == last_error_;
  last_error_ = text;
  board_.update([&](StatusSnapshot& st) {
    st.device.power_meter = status_;
    st.device.error = text;
    if (!repeated) board_.append_log(st, LogLevel::warning, text);
  });
}

void PowerMeterWorker::disconnect() {
  if (!device_) return;
  device_.reset();
  latest_.publish(nullptr);
  status_ = PowerMeterStatus{};
  board_.update([&](StatusSnapshot& st) {
    st.device.power_meter = status_;
    board_.append_log(st, LogLevel::info, "power meter " + uri_ + " disconnected");
  });
  uri_.clear();
}

void PowerMeterWorker::follow_laser() {
  // The optical profile's calibration word is the wavelength; an RF sensor keeps its frequency.
  if (!options_.light || device_->profile() != instruments::PowerMeterProfile::optical) return;
  const double nm = options_.light().wavelength_nm;
  if (nm <= 0 || std::abs(nm - wavelength_nm_) < k_wavelength_step_nm) return;
  wavelength_nm_ = nm;
  if (auto r = device_->set_wavelength_nm(nm); !r)
    error(fmt::format("power meter {}: wavelength {:.1f} nm: {}", uri_, nm, r.error().message));
}

void PowerMeterWorker::connect(const std::string& uri) {
  disconnect();
  uri_ = uri;
  status_.connection = Connection::connecting;
  publish();
  auto dev = options_.open(uri, options_.light);
  if (!dev) {
    status_.connection = Connection::failed;
    error("power meter " + uri + ": " + dev.error().message);
    return;
  }
  device_ = std::move(*dev);
  const auto& id = device_->identity();
  status_.connection = Connection::connected;
  status_.model = id.vendor + " " + id.model;
  status_.serial = id.serial;
  status_.error.clear();
  last_error_.clear();
  failures_ = 0;
  wavelength_nm_ = 0;
  board_.update([&](StatusSnapshot& st) {
    status_.uri = uri_;
    st.device.power_meter = status_;
    board_.append_log(st, LogLevel::info,
                      fmt::format("power meter {} connected: {} {} (serial {})", uri, id.vendor, id.model, id.serial));
  });
}

void PowerMeterWorker::handle(UiCommand& c) {
  if (const auto* v = std::get_if<cmd::Connect>(&c))
    connect(v->uri);
  else if (holds<cmd::Disconnect>(c))
    disconnect();
}

std::chrono::milliseconds PowerMeterWorker::step(std::stop_token stop) {
  if (!device_) return 50ms;
  if (const auto now = SteadyClock::now(); now < retry_after_)
    return std::min<std::chrono::milliseconds>(50ms, std::chrono::ceil<std::chrono::milliseconds>(retry_after_ - now));
  follow_laser();
  auto r = device_->read_power();  // waits out the poll interval since the previous read
  if (stop.stop_requested()) return 0ms;
  status_.bad_replies = device_->bad_replies();
  if (!r) {
    error("power meter " + uri_ + ": " + r.error().message);
    retry_after_ = SteadyClock::now() + 500ms;  // do not spin on a failing device
    if (++failures_ >= k_failures_before_reconnect) {
      failures_ = 0;
      if (auto rc = device_->reconnect(); !rc) error("power meter " + uri_ + ": reconnect: " + rc.error().message);
    }
    return 0ms;
  }
  failures_ = 0;
  last_error_.clear();
  status_.error.clear();
  status_.power_at_sample_mw = r->power_mw;
  status_.reading_timestamp_utc = r->timestamp_utc;
  status_.reading_s = board_.seconds_since_start();
  ++status_.readings;
  latest_.publish(std::make_shared<PowerAtSample>(PowerAtSample{r->power_mw, r->timestamp_utc, SteadyClock::now()}));
  publish();
  return 0ms;
}

}  // namespace ramanbench::core::bench
