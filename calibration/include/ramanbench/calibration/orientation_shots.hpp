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

#include <Eigen/Geometry>

namespace ramanbench::calibration {

// The rate at which the sensor model with parameters `theta` (its bias included) gives the
// shot's measured probability: Newton steps from the shot's reference rate, each limited to a
// quarter fringe. A probability beyond the fringe's reach gives the rate at its nearest
// extremum.
double recover_rate(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot);
// Whether the shot determines a rate at all: the phase-modulation cycle puts half the shots
// near a fringe extremum, where dP/domega vanishes; a shot is usable when its slope is at
// least half the steepest slope a quarter fringe either side.
bool rate_is_determined(const SensorModel& model, const ModelParams<double>& theta, const Shot& shot, double omega);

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
// `calibrated` and with scenario.nominal, sums rate x cycle for each over the shots the bench
// put at mid-fringe (rate_is_determined with the nominal at the reference rate) and compares
// with the same sum of the true shot rates. Needs scenario.truth and runs >= 1.
Result<ShotOrientationMonteCarlo> shot_orientation_monte_carlo(const Trajectory& traj, const Scenario& scenario,
                                                               const ModelParams<double>& calibrated, int runs);

}  // namespace ramanbench::calibration

namespace ramanbench::calibration {

// The three-axis variant: the attitude from strapdown integration of a gyro (the trajectory's
// rates plus the given gyro errors), and the same with the AI taking over the gyro's rate about
// its axis: the gyro's rate along n_AI is shifted by a 30 s low pass of the AI's rate minus
// the gyro's mean over each shot's sequence. The AI thus sets the along-axis offset (bias and
// its walk); the gyro keeps the motion between shots, its white noise and the other axes (the
// AI observes 20 % of each cycle and cannot replace them). Each attitude is compared with the
// integration of the true rates; errors are the small rotation C_true^T C about each body axis.
struct AttitudeErrors {
  Eigen::Vector3d rms_rad = Eigen::Vector3d::Zero();  // about body x, y, z
  Eigen::Vector3d end_rad = Eigen::Vector3d::Zero();
};
struct ThreeAxisRun {
  AttitudeErrors gyro_only, ai_uncalibrated, ai_calibrated;
};
struct ThreeAxisMonteCarlo {
  std::vector<ThreeAxisRun> runs;
  Eigen::Vector3d mean_rms_gyro = Eigen::Vector3d::Zero(), mean_rms_uncalibrated = Eigen::Vector3d::Zero(),
                  mean_rms_calibrated = Eigen::Vector3d::Zero();
  // About the AI axis: 100 (1 - RMS_cal / RMS_unc), mean and sigma over the runs.
  double mean_improvement_pct = 0, sd_improvement_pct = 0;
};
Result<ThreeAxisMonteCarlo> three_axis_monte_carlo(const Trajectory& traj, const Scenario& scenario,
                                                   const ModelParams<double>& calibrated, int runs,
                                                   double gyro_arw_rad_per_sqrt_s,
                                                   double gyro_bias_walk_rad_s_per_sqrt_s);

}  // namespace ramanbench::calibration
