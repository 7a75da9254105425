// The orientation evaluation from simulated shots (issue 17, item 4): the AI's rate recovered
// from each shot's measured probability, with the calibrated and with the nominal parameters,
// integrated over the shots and compared with the true shot rates integrated the same way, over
// Monte Carlo seeds of the shot noise (docs/calibration.md, "Orientation from shots").
#pragma once

#include <cstdint>
#include <vector>

#include "ramanbench/calibration/measurements.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/trajectory.hpp"

namespace ramanbench::calibration {

// The rate at which the sensor model with parameters `theta` (its bias included) gives the
// shot's measured probability: Newton steps from the shot's reference rate, where the bench
// commands mid-fringe, each limited to a quarter fringe. A probability beyond the fringe's
// reach gives the rate at its nearest extremum.
double recover_rate(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot);

struct ShotOrientation {
  double rms_calibrated_rad = 0, rms_uncalibrated_rad = 0;
  double end_calibrated_rad = 0, end_uncalibrated_rad = 0;
  double improvement_pct = 0;  // 100 (1 - RMS_cal / RMS_unc)
};

struct ShotOrientationMonteCarlo {
  std::vector<ShotOrientation> runs;
  double mean_improvement_pct = 0, sd_improvement_pct = 0;
  double mean_rms_calibrated_rad = 0, mean_rms_uncalibrated_rad = 0;
};

// `runs` seeds from scenario.noise.seed: each simulates the shots along `traj` (projection,
// detection and laser-phase noise; scenario.truth), recovers every shot's rate with
// `calibrated` and with scenario.nominal, sums rate x cycle for each and compares with the
// same sum of the true shot rates. Needs scenario.truth and runs >= 1.
Result<ShotOrientationMonteCarlo> shot_orientation_monte_carlo(const Trajectory& traj, const Scenario& scenario,
                                                               const ModelParams<double>& calibrated, int runs);

}  // namespace ramanbench::calibration
