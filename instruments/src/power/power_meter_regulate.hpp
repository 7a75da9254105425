// Laser power feedback: adjusts a laser's setpoint until the power meter reads a target
// power at the sample. Device-agnostic (two functions), so the batch runner can pass its
// laser and the `power_at_sample_mw` hook, and tests a simulated laser and sensor.
#pragma once

#include <functional>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

struct PowerRegulationOptions {
  double target_mw = 0;              // wanted power at the sample
  double tolerance_fraction = 0.02;  // done when |measured - target| <= tolerance x target
  int max_steps = 8;                 // setpoint changes before giving up
  int readings_per_step = 3;         // averaged after each change (the meter is noisy)
  double max_setpoint_mw = 0;        // the laser's limit: never asked for more
  double min_measurable_mw = 1e-3;   // below this the sensor sees no laser
};

struct PowerRegulationStep {
  double setpoint_mw = 0;
  double measured_mw = 0;
};

struct PowerRegulationResult {
  double setpoint_mw = 0;
  double measured_mw = 0;
  std::vector<PowerRegulationStep> steps;  // every setpoint tried, in order
};

// Starts at `initial_setpoint_mw`; the next setpoint scales by target/measured, then follows
// the secant through the last two steps (which also absorbs a sensor offset). Errors: the
// sensor reads nothing (laser not emitting), the target needs more than max_setpoint_mw, or
// no convergence within max_steps; a failing set or read is passed through.
Result<PowerRegulationResult> regulate_power_at_sample(const std::function<Result<void>(double)>& set_setpoint_mw,
                                                       const std::function<Result<double>()>& read_power_mw,
                                                       double initial_setpoint_mw,
                                                       const PowerRegulationOptions& options);

}  // namespace ramanbench::instruments
