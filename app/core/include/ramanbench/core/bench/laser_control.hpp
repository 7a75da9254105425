// The bench's laser (docs/architecture.md, "Device workers"): one DeviceWorker thread owns the
// LaserSource opened from a URI through a LaserPoller, turns the GUI's laser commands into
// laser commands under the arming rules, polls the status, beats the watchdog while the frame
// loop renews its lease, logs each result and publishes the mapped status. Safety commands
// (Stop, Disarm, emission off) are taken ahead of anything queued before them.
//
// Thread contract: submit(), renew_lease(), light() and pending() from any thread, never
// waiting on the device; everything else runs on the worker thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "ramanbench/core/bench/status_board.hpp"
#include "ramanbench/core/device_worker.hpp"
#include "ramanbench/core/laser_poller.hpp"

namespace ramanbench::core::bench {

using LaserOpener = std::function<Result<std::unique_ptr<instruments::LaserSource>>(std::string_view uri)>;

// What the spectrometer's sample sees of the laser (read from the spectrometer thread).
struct LaserLight {
  bool emitting = false;
  double power_mw = 0, wavelength_nm = 0;
};

struct LaserControlOptions {
  LaserOpener open;           // required
  LaserWorkerOptions worker;  // poll period, lease
  std::size_t queue_capacity = 64;
};

class LaserControl final : DeviceHandler<UiCommand> {
 public:
  LaserControl(StatusBoard& board, LaserControlOptions options);
  ~LaserControl() override;  // shutdown()
  LaserControl(const LaserControl&) = delete;
  LaserControl& operator=(const LaserControl&) = delete;

  // Connect, Disconnect, Arm, Disarm, Stop, SetEmission, SetPower, SetWavelength, ApplyLambdaOpt.
  PushResult submit(UiCommand command) { return worker_.submit(std::move(command)); }
  // Emission off (verified), disconnect, join the thread. Idempotent; nothing is taken after.
  void shutdown() { worker_.stop(); }
  void renew_lease() { renew_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] LaserLight light() const;
  [[nodiscard]] std::vector<UiCommand> pending() const { return worker_.pending(); }

 private:
  struct Outcome {
    LaserCommandKind kind;
    std::string what;
    Result<void> result;
  };

  void handle(UiCommand& c) override;
  std::chrono::milliseconds step(std::stop_token stop) override;
  void finish() override { disconnect(); }

  void on(const cmd::Connect& c);
  void on(const cmd::Disconnect&) { disconnect(); }
  void on(const cmd::Stop&);
  void on(const cmd::Disarm&);
  void on(const cmd::SetEmission& c);
  void on(const cmd::Arm&);
  void on(const cmd::SetPower& c);
  void on(const cmd::SetWavelength& c);
  void on(const cmd::ApplyLambdaOpt& c);
  template <class Other>
  void on(const Other&) {}  // not a laser command

  void take_lease_renewal();
  void send(LaserCommandKind kind, double value, std::string what);
  void disconnect();
  void publish(bool force);
  void warn(const std::string& text);
  double clamp_wavelength(double nm, const char* what);

  StatusBoard& board_;
  LaserControlOptions options_;
  std::atomic<bool> renew_{false};
  LatestValue<LaserLight> light_;
  // Worker-thread state.
  std::optional<LaserPoller> poller_;
  std::string uri_;
  bool operator_armed_ = false;
  double power_setpoint_mw_ = 0;
  double wavelength_setpoint_nm_ = 0;
  std::vector<Outcome> outcomes_;  // logged after the poll that follows them
  std::uint64_t last_polls_ = 0;
  std::chrono::steady_clock::time_point last_publish_{};
  DeviceWorker<UiCommand> worker_;  // last: its thread stops before the rest goes
};

}  // namespace ramanbench::core::bench
