// What a laser's worker thread does with the LaserSource it owns (docs/architecture.md,
// "Device workers"): runs a command under the safety policy, polls the status at the poll
// period, beats the device watchdog while the lease is renewed and publishes a LaserSnapshot.
// LaserWorker (the CLI and the batch runner) and bench::LaserControl (the GUI) both run one
// of these as the handler side of a DeviceWorker.
//
// Thread contract: every member but snapshot() runs on the one thread that owns the poller
// (the worker thread once it runs); snapshot() may be read from any thread and never waits.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "ramanbench/core/latest_value.hpp"
#include "ramanbench/core/laser_safety.hpp"
#include "ramanbench/instruments/laser_source.hpp"

namespace ramanbench::core {

struct LaserSnapshot {
  instruments::LaserStatus status;
  instruments::LaserIdentity identity;
  bool connected = false;
  bool emission_requested = false;
  std::string last_error;       // latest driver or policy error, "" if none
  std::string shutdown_reason;  // why emission was last switched off by the policy
  std::uint64_t polls = 0;
  std::uint64_t beats = 0;
};

enum class LaserCommandKind : std::uint8_t { set_power_mw, set_wavelength_nm, arm, enable_emission, disable_emission };

struct LaserWorkerOptions {
  std::chrono::milliseconds poll_period{20};  // 50 Hz
  std::chrono::milliseconds lease{1000};      // the front end renews at least this often
  std::size_t queue_capacity = 16;
};

class LaserPoller {
 public:
  LaserPoller(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock, LaserWorkerOptions options);

  // Connects (emission off), publishes the first snapshot and starts the lease.
  Result<void> connect();
  // One command; any driver error while emission is requested switches emission off.
  Result<void> execute(LaserCommandKind kind, double value);
  void renew_lease() { safety_.renew_lease(); }
  // Polls when the period is due, or at once after commands (`force`), so whoever waits for a
  // command's result sees its effect. Returns the time left until the next poll.
  std::chrono::milliseconds step(bool force);
  // Emission off, then a status read that shows it, then disconnect. An error when the device
  // did not answer, so a front end never claims "emission off" it has not seen.
  Result<instruments::LaserStatus> shut_down();

  [[nodiscard]] std::shared_ptr<const LaserSnapshot> snapshot() const { return snapshot_.load(); }

 private:
  void publish(const Result<instruments::LaserStatus>& status);

  std::unique_ptr<instruments::LaserSource> laser_;
  LaserWorkerOptions options_;
  LaserSafety safety_;
  LatestValue<LaserSnapshot> snapshot_;
  std::string last_error_;
  std::uint64_t polls_ = 0;
  std::chrono::steady_clock::time_point next_poll_{};
};

}  // namespace ramanbench::core
