// Orientation evaluation on simulated truth: a yaw profile like dataset 2 (a slow vehicle
// turning -174 deg net in 353 s), an AI axis along body z with known scale error and bias.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/calibration/ins/orientation_eval.hpp"

namespace ramanbench::calibration::ins {
namespace {

struct Truth {
  std::vector<double> t, yaw_rate;
  std::vector<Eigen::Vector3d> euler;
};

Truth make_truth() {
  Truth tr;
  const double dt = 0.1;
  for (int k = 0; k <= 3530; ++k) {
    const double t = k * dt;
    tr.t.push_back(t);
    // Net -174 deg over 353 s plus a +-10 deg/s weave; small roll and pitch.
    const double net = -174 * k_deg / 353.0;
    tr.yaw_rate.push_back(net + 20 * k_deg * std::sin(2 * k_pi * t / 30.0) * 0.5);
    const double yaw = net * t - 10 * k_deg * 30.0 / (2 * k_pi) * (std::cos(2 * k_pi * t / 30.0) - 1.0);
    tr.euler.emplace_back(0.0, 0.0, yaw);
  }
  return tr;
}

TEST(OrientationEval, UncalibratedErrorIsTheClosedForm) {
  const Truth tr = make_truth();
  const AiAxisParams truth{1e-4, 1e-6};
  const auto meas = ai_measured_rate(tr.yaw_rate, truth);
  const auto ref = integrate_rate(tr.t, tr.yaw_rate, 0.3);
  auto c = compare_orientation(tr.t, meas, ref, truth);
  ASSERT_TRUE(c) << c.error().message;
  // Uncalibrated error = eps (theta - theta0) + b t, exactly under the same trapezoid rule.
  for (std::size_t i = 0; i < tr.t.size(); i += 500) {
    const double expect = truth.scale_error * (ref[i] - ref[0]) + truth.bias_rad_s * tr.t[i];
    EXPECT_NEAR(c->uncalibrated_rad[i] - ref[i], expect, 1e-12);
  }
  EXPECT_NEAR(c->rms_calibrated_rad, 0.0, 1e-12);
  EXPECT_NEAR(c->improvement_pct, 100.0, 1e-6);
  // The error budget of C2 (docs/calibration.md, "The paper's claims"): the bias alone gives b * 353 s = 0.35 mrad.
  EXPECT_NEAR(c->uncalibrated_rad.back() - ref.back(), 1e-4 * (ref.back() - ref[0]) + 1e-6 * 353, 1e-12);
  EXPECT_GT(c->max_uncalibrated_rad, 1e-6 * 353 - 1e-4 * std::abs(ref.back() - ref[0]));
}

TEST(OrientationEval, PartialCalibrationGivesAProportionalGain) {
  const Truth tr = make_truth();
  const AiAxisParams truth{2e-4, 0.0};
  const auto meas = ai_measured_rate(tr.yaw_rate, truth);
  const auto ref = integrate_rate(tr.t, tr.yaw_rate);
  // Calibration that removes 65 % of the scale error leaves 35 % of the angle error.
  auto c = compare_orientation(tr.t, meas, ref, AiAxisParams{0.65 * 2e-4 / (1 + 0.35 * 2e-4), 0.0});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->improvement_pct, 65.0, 0.1);
}

TEST(OrientationEval, RateFromAttitudeRecoversTheYawRate) {
  const Truth tr = make_truth();
  auto rate = axis_rate_from_attitude(tr.t, tr.euler, Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(rate) << rate.error().message;
  double worst = 0;
  for (std::size_t i = 1; i + 1 < tr.t.size(); ++i) worst = std::max(worst, std::abs((*rate)[i] - tr.yaw_rate[i]));
  EXPECT_LT(worst, 1e-4);  // central differences at 10 Hz on a 30 s weave
  // Earth rate along the vertical is added when an inertial rate is asked for.
  auto inertial = axis_rate_from_attitude(tr.t, tr.euler, Eigen::Vector3d::UnitZ(), earth_rate_ned(0.5));
  ASSERT_TRUE(inertial);
  EXPECT_NEAR((*inertial)[100] - (*rate)[100], earth_rate_ned(0.5).z(), 1e-9);
}

TEST(OrientationEval, RejectsBadInput) {
  const std::vector<double> t{0, 1, 1}, w{0, 0, 0};
  std::vector<Eigen::Vector3d> e(3, Eigen::Vector3d::Zero());
  EXPECT_FALSE(axis_rate_from_attitude(t, e, Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(axis_rate_from_attitude(std::vector<double>{0, 1, 2}, e, Eigen::Vector3d(0, 0, 2)));
  EXPECT_FALSE(compare_orientation(std::vector<double>{0, 1}, w, w, {}));
  // No uncalibrated error at all: no percentage to state.
  EXPECT_FALSE(compare_orientation(std::vector<double>{0, 1, 2}, w, w, {}));
}

}  // namespace
}  // namespace ramanbench::calibration::ins
