// The bench's power meter: one thread owns the PowerMeter opened from a URI (sim:power-meter,
// hid://20ce:0011), reads it at the meter's own pace (5 Hz by default: read_power() waits out
// the poll interval), keeps its calibration word on the laser's wavelength and publishes the
// latest reading, both into the status board and for the spectrometer worker to stamp on
// each spectrum. The GUI thread never touches the device.
//
// Thread contract: submit() and power_at_sample_mw() from any thread, never waiting on the
// device; the device and its state live on the worker thread.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "ramanbench/core/bench/status_board.hpp"
#include "ramanbench/core/device_worker.hpp"
#include "ramanbench/instruments/power_meter.hpp"

namespace ramanbench::core::bench {

// Opens a power meter by URI; `light` is what the bench's laser emits (a simulated sensor
// measures coupling x that power).
using PowerMeterOpener = std::function<Result<std::unique_ptr<instruments::PowerMeter>>(
    std::string_view uri, instruments::LaserIlluminationFn light)>;

// The default opener: instruments::open_power_meter with the laser as the sensor's light.
Result<std::unique_ptr<instruments::PowerMeter>> open_bench_power_meter(std::string_view uri,
                                                                        instruments::LaserIlluminationFn light);

// One good reading as the worker last published it.
struct PowerAtSample {
  double power_mw = 0;
  std::string timestamp_utc;
  std::chrono::steady_clock::time_point at{};
};

struct PowerMeterWorkerOptions {
  PowerMeterOpener open = open_bench_power_meter;
  instruments::LaserIlluminationFn light;  // the bench's laser (wavelength 0 when none)
  std::size_t queue_capacity = 16;
};

class PowerMeterWorker final : DeviceHandler<UiCommand> {
 public:
  PowerMeterWorker(StatusBoard& board, PowerMeterWorkerOptions options);
  ~PowerMeterWorker() override;  // joins (at most one read, bounded by the driver's reply timeout)
  PowerMeterWorker(const PowerMeterWorker&) = delete;
  PowerMeterWorker& operator=(const PowerMeterWorker&) = delete;

  // Connect and Disconnect; others are ignored.
  PushResult submit(UiCommand command) { return worker_.submit(std::move(command)); }
  // The latest good reading if it is younger than `max_age` (any thread, never waits).
  [[nodiscard]] std::optional<double> power_at_sample_mw(std::chrono::steady_clock::duration max_age) const;

 private:
  void handle(UiCommand& c) override;
  std::chrono::milliseconds step(std::stop_token stop) override;

  void connect(const std::string& uri);
  void disconnect();
  void publish();
  void error(const std::string& text);
  void follow_laser();

  StatusBoard& board_;
  PowerMeterWorkerOptions options_;
  LatestValue<PowerAtSample> latest_;
  // Worker-thread state.
  std::unique_ptr<instruments::PowerMeter> device_;
  std::string uri_;
  PowerMeterStatus status_;
  double wavelength_nm_ = 0;  // what the calibration word was last set to
  int failures_ = 0;
  std::string last_error_;  // logged once while it repeats
  std::chrono::steady_clock::time_point retry_after_{};
  DeviceWorker<UiCommand> worker_;  // last: started after everything it uses exists
};

}  // namespace ramanbench::core::bench
