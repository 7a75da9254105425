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

struct PowerMeterWorker::State {
  std::unique_ptr<instruments::PowerMeter> device;
  std::string uri;
  PowerMeterStatus status;
  double wavelength_nm = 0;  // what the calibration word was last set to
  int failures = 0;
  std::string last_error;  // logged once while it repeats
  SteadyClock::time_point retry_after{};
};

PowerMeterWorker::PowerMeterWorker(StatusBoard& board, PowerMeterWorkerOptions options)
    : board_(board),
      options_(std::move(options)),
      queue_(options_.queue_capacity),
      thread_([this](std::stop_token st) { run(std::move(st)); }) {}

PowerMeterWorker::~PowerMeterWorker() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

PushResult PowerMeterWorker::submit(UiCommand command) { return queue_.try_push(std::move(command)); }

std::optional<double> PowerMeterWorker::power_at_sample_mw(SteadyClock::duration max_age) const {
  const auto p = latest_.load();
  if (!p || SteadyClock::now() - p->at > max_age) return std::nullopt;
  return p->power_mw;
}

void PowerMeterWorker::run(std::stop_token stop) {
  State s;
  auto publish = [&] {
    s.status.uri = s.uri;
    board_.update([&](StatusSnapshot& st) { st.device.power_meter = s.status; });
  };
  auto error = [&](const std::string& text) {
    s.status.error = text;
    const bool repeated = text == s.last_error;
    s.last_error = text;
    board_.update([&](StatusSnapshot& st) {
      st.device.power_meter = s.status;
      st.device.error = text;
      if (!repeated) board_.append_log(st, LogLevel::warning, text);
    });
  };
  auto disconnect = [&] {
    if (!s.device) return;
    s.device.reset();
    latest_.publish(nullptr);
    s.status = PowerMeterStatus{};
    board_.update([&](StatusSnapshot& st) {
      st.device.power_meter = s.status;
      board_.append_log(st, LogLevel::info, "power meter " + s.uri + " disconnected");
    });
    s.uri.clear();
  };
  auto follow_laser = [&] {
    // The optical profile's calibration word is the wavelength; an RF sensor keeps its frequency.
    if (!options_.light || s.device->profile() != instruments::PowerMeterProfile::optical) return;
    const double nm = options_.light().wavelength_nm;
    if (nm <= 0 || std::abs(nm - s.wavelength_nm) < k_wavelength_step_nm) return;
    s.wavelength_nm = nm;
    if (auto r = s.device->set_wavelength_nm(nm); !r)
      error(fmt::format("power meter {}: wavelength {:.1f} nm: {}", s.uri, nm, r.error().message));
  };
  auto connect = [&](const std::string& uri) {
    disconnect();
    s.uri = uri;
    s.status.connection = Connection::connecting;
    publish();
    auto dev = options_.open(uri, options_.light);
    if (!dev) {
      s.status.connection = Connection::failed;
      error("power meter " + uri + ": " + dev.error().message);
      return;
    }
    s.device = std::move(*dev);
    const auto& id = s.device->identity();
    s.status.connection = Connection::connected;
    s.status.model = id.vendor + " " + id.model;
    s.status.serial = id.serial;
    s.status.error.clear();
    s.last_error.clear();
    s.failures = 0;
    s.wavelength_nm = 0;
    board_.update([&](StatusSnapshot& st) {
      s.status.uri = s.uri;
      st.device.power_meter = s.status;
      board_.append_log(
          st, LogLevel::info,
          fmt::format("power meter {} connected: {} {} (serial {})", uri, id.vendor, id.model, id.serial));
    });
  };

  while (!stop.stop_requested()) {
    while (auto c = queue_.try_pop()) {
      if (const auto* v = std::get_if<cmd::Connect>(&*c))
        connect(v->uri);
      else if (holds<cmd::Disconnect>(*c))
        disconnect();
    }
    if (!s.device || SteadyClock::now() < s.retry_after) {
      queue_.wait_for(stop, 50ms);
      continue;
    }
    follow_laser();
    auto r = s.device->read_power();  // waits out the poll interval since the previous read
    if (stop.stop_requested()) break;
    s.status.bad_replies = s.device->bad_replies();
    if (!r) {
      error("power meter " + s.uri + ": " + r.error().message);
      s.retry_after = SteadyClock::now() + 500ms;  // do not spin on a failing device
      if (++s.failures >= k_failures_before_reconnect) {
        s.failures = 0;
        if (auto rc = s.device->reconnect(); !rc) error("power meter " + s.uri + ": reconnect: " + rc.error().message);
      }
      continue;
    }
    s.failures = 0;
    s.last_error.clear();
    s.status.error.clear();
    s.status.power_at_sample_mw = r->power_mw;
    s.status.reading_timestamp_utc = r->timestamp_utc;
    s.status.reading_s = board_.seconds_since_start();
    ++s.status.readings;
    latest_.publish(std::make_shared<PowerAtSample>(PowerAtSample{r->power_mw, r->timestamp_utc, SteadyClock::now()}));
    publish();
  }
}

}  // namespace ramanbench::core::bench
