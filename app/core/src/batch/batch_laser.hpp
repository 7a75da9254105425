// The batch runner's laser (docs/architecture.md, "The batch runner"): a LaserWorker opened
// from the plan's URI with a lease that outlives a spectrum, driven synchronously through a
// LaserSession. It sets wavelength and power, arms, switches emission on and waits until the
// laser has settled, regulates the power at the sample on a meter, and switches off.
//
// Thread contract: the runner's thread only; the worker inside owns the device.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ramanbench/core/batch/plan.hpp"
#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/core/laser_session.hpp"
#include "ramanbench/core/laser_worker.hpp"
#include "ramanbench/instruments/power_meter.hpp"

namespace ramanbench::core::batch {

// Why the laser is not emitting, for the operator: the policy's reason, faults, interlock.
std::string emission_fault(const LaserSnapshot& s);

class BatchLaser {
 public:
  BatchLaser(const Plan& plan, const RunOptions& options, std::function<void(const std::string&)> log);

  // Opens and connects the plan's laser (emission off) and starts its worker.
  Result<void> open();
  // What the simulated instruments see of the laser: its worker's latest snapshot.
  [[nodiscard]] instruments::LaserIlluminationFn illumination() const;
  // The optical power meter's calibration word follows the wavelength set.
  void follow_with(std::shared_ptr<instruments::PowerMeter> meter) { meter_ = std::move(meter); }

  // Wavelength and power as a step needs them, emission on and settled; true if anything changed.
  Result<bool> set(double wavelength_nm, double power_mw);
  // Proportional regulation of the set-point until the meter reads `target_mw` at the sample.
  Result<void> regulate(double target_mw, double wavelength_nm, const std::function<Result<double>()>& meter);
  // Emission off (when on) and, for darks, until the laser says it stopped emitting.
  Result<void> off();
  Result<void> off_and_dark();
  // The run's end, after off(): a status read that shows emission off, then disconnect. Says
  // how the laser was left: verified, or UNKNOWN with the reason (`off_result` first).
  std::string shut_down(const Result<void>& off_result);

  Result<void> check_emitting() const;
  // Waits for a status read at or after `t` (the end of an exposure).
  Result<void> await_status_after(std::chrono::steady_clock::time_point t);
  Result<void> pause(std::chrono::milliseconds d) { return session_->pause(d); }
  void renew() const {
    if (session_) session_->renew();
  }
  [[nodiscard]] bool open_now() const { return session_ != nullptr; }
  [[nodiscard]] std::shared_ptr<const LaserSnapshot> snapshot() const { return worker_->snapshot(); }
  [[nodiscard]] double power_setpoint_mw() const { return set_power_mw_; }
  [[nodiscard]] double wavelength_setpoint_nm() const { return set_wavelength_nm_; }

 private:
  Result<void> settle(double wavelength_nm, double power_mw);

  const Plan& plan_;
  const RunOptions& opt_;
  std::function<void(const std::string&)> log_;
  std::unique_ptr<LaserWorker> worker_;
  std::unique_ptr<LaserSession> session_;
  std::shared_ptr<instruments::PowerMeter> meter_;
  bool emitting_ = false;  // what the runner asked for
  double set_wavelength_nm_ = 0, set_power_mw_ = 0;
  bool warmed_up_ = false;
};

}  // namespace ramanbench::core::batch
