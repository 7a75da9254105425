// Software-in-the-loop measurement generator: from a trajectory's reference rates and
// specific forces and a scenario's true parameters, the AI shots a real sensor would give,
// with quantum-projection and detection noise. Deterministic for a given seed.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "ramanbench/calibration/measurements.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/trajectory.hpp"

namespace ramanbench::calibration {

// The trajectory quantities of one sequence starting at t0_s (see ShotInput).
ShotInput shot_input_at(const Trajectory& traj, const SensorConfig& sensor, double t0_s);

// The laser phase the bench commands: pi/2 minus the inertial phase predicted from the
// nominal parameters, plus the step of the phase-modulation cycle, wrapped to [0, 2 pi).
double commanded_phase(const SensorModel& model, const ModelParams<double>& nominal, ShotInput in, std::size_t shot);

// Needs scenario.truth. Errors name the scenario or trajectory. The atoms move with `traj`
// (the truth); the shots' recorded inputs (reference rate, specific forces, kinematic term)
// and the commanded phase come from `reference` when given (an INS solution or the raw gyro),
// as a real sensor would see them, and from `traj` otherwise (a perfect reference). With a
// reference the shots span the time both cover.
Result<MeasurementSet> simulate_measurements(const Trajectory& traj, const Scenario& scenario,
                                             const Trajectory* reference = nullptr);

// A reference as a gyro of the given quality would give it: the trajectory's rates plus, on
// every axis, white noise of angle random walk `arw` (sigma arw / sqrt(dt) per sample) and a
// bias random walk of `bias_walk` rad/s/sqrt(s) from zero. Forces are left as they are.
Trajectory with_gyro_errors(const Trajectory& traj, double arw_rad_per_sqrt_s, double bias_walk_rad_s_per_sqrt_s,
                            std::uint64_t seed);

// Normal deviates from mt19937_64 by Box-Muller, the same on every standard library.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed);
  double next();

 private:
  std::mt19937_64 engine_;  // its output sequence is fixed by the standard
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace ramanbench::calibration
