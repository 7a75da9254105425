// The EKF core: the scalar path equals the textbook update and the LDLT vector path, the
// Joseph form keeps P symmetric, gating leaves the state alone, hybrid propagation matches
// the exact discretisation, chi-square bounds match docs/calibration.md, "Consistency and gating", and a linear
// Monte Carlo gives NEES and NIS inside them.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "ramanbench/calibration/ekf.hpp"
#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench::calibration;

TEST(Ekf, ScalarUpdateEqualsTextbookAndVectorPath) {
  Eigen::Matrix3d P;
  P << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2;
  const Eigen::Vector3d x(1, 2, 3), H(0.3, -1.0, 2.0);
  const double R = 0.7, y = 0.9;
  Ekf<3> a(x, P), b(x, P);
  const auto u = a.update_scalar(y, H, R, 1e9);
  ASSERT_TRUE(u.accepted);
  const double S = H.dot(P * H) + R;
  const Eigen::Vector3d K = P * H / S;
  EXPECT_NEAR(u.variance, S, 1e-12);
  EXPECT_NEAR(u.nis, y * y / S, 1e-12);
  EXPECT_TRUE(a.x().isApprox(x + K * y, 1e-12));
  EXPECT_TRUE(a.P().isApprox(P - K * H.transpose() * P, 1e-12));
  EXPECT_TRUE(a.P().isApprox(a.P().transpose(), 0));
  const auto [nis, ok] =
      b.update<1>(Eigen::Matrix<double, 1, 1>(y), H.transpose(), Eigen::Matrix<double, 1, 1>(R), 1e9);
  ASSERT_TRUE(ok);
  EXPECT_NEAR(nis, u.nis, 1e-12);
  EXPECT_TRUE(b.x().isApprox(a.x(), 1e-12));
  EXPECT_TRUE(b.P().isApprox(a.P(), 1e-12));
}

TEST(Ekf, JosephFormForASuboptimalGain) {
  // With the gain computed from a wrong S the short form P - K H P is wrong; Joseph is not.
  Eigen::Matrix2d P;
  P << 2, 0.3, 0.3, 1;
  const Eigen::Vector2d H(1, 0.5);
  const double R = 0.4, S_wrong = 10.0;
  Ekf<2> f(Eigen::Vector2d::Zero(), P);
  f.apply_scalar(0.0, H, P * H, R, S_wrong);
  const Eigen::Vector2d K = P * H / S_wrong;
  const Eigen::Matrix2d IKH = Eigen::Matrix2d::Identity() - K * H.transpose();
  EXPECT_TRUE(f.P().isApprox(IKH * P * IKH.transpose() + R * K * K.transpose(), 1e-12));
}

TEST(Ekf, GateRejectsAndLeavesStateAlone) {
  Ekf<2> f(Eigen::Vector2d(1, 1), Eigen::Matrix2d::Identity());
  const auto u = f.update_scalar(10.0, Eigen::Vector2d(1, 0), 1.0, 9.0);
  EXPECT_FALSE(u.accepted);
  EXPECT_NEAR(u.nis, 50.0, 1e-12);
  EXPECT_EQ(f.x(), Eigen::Vector2d(1, 1));
  EXPECT_EQ(f.P(), Eigen::Matrix2d::Identity());
}

TEST(Ekf, HybridPropagationOfWhiteAcceleration) {
  // x' = v, v' = w with E[w^2] = q: exact Qd = q [[dt^3/3, dt^2/2], [dt^2/2, dt]].
  const double q = 0.2, dt = 1e-3;
  Eigen::Matrix2d F;
  F << 0, 1, 0, 0;
  Eigen::Matrix2d GQG = Eigen::Matrix2d::Zero();
  GQG(1, 1) = q;
  Ekf<2> f(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero());
  for (int i = 0; i < 1000; ++i) f.predict_hybrid(f.x(), F, GQG, dt);
  const double T = 1.0;
  EXPECT_NEAR(f.P()(0, 0), q * T * T * T / 3, 1e-3 * q);
  EXPECT_NEAR(f.P()(0, 1), q * T * T / 2, 1e-3 * q);
  EXPECT_NEAR(f.P()(1, 1), q * T, 1e-9);
}

TEST(Ekf, ChiSquareBounds) {
  const auto b100 = chi2_mean_bounds(100, 1), b500 = chi2_mean_bounds(500, 1);
  EXPECT_NEAR(b100.first, 0.74, 0.005);
  EXPECT_NEAR(b100.second, 1.30, 0.005);
  EXPECT_NEAR(b500.first, 0.88, 0.005);
  EXPECT_NEAR(b500.second, 1.13, 0.005);
  const auto n3 = chi2_mean_bounds(50, 3), n11 = chi2_mean_bounds(50, 11), n12 = chi2_mean_bounds(50, 12);
  EXPECT_NEAR(n3.first, 2.36, 0.01);
  EXPECT_NEAR(n3.second, 3.72, 0.01);
  EXPECT_NEAR(n11.first, 9.74, 0.01);
  EXPECT_NEAR(n11.second, 12.34, 0.01);
  EXPECT_NEAR(n12.first, 10.68, 0.01);
  EXPECT_NEAR(n12.second, 13.40, 0.01);
}

TEST(Ekf, LinearMonteCarloIsConsistent) {
  // 200 runs of a 3-state random constant seen through varying scalar projections: the mean
  // NEES lies in its chi2(3) bounds and the mean NIS in its chi2(1) bounds.
  NormalSource rng(123);
  double nees = 0, nis = 0;
  int shots = 0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    const Eigen::Vector3d truth(rng.next(), rng.next(), rng.next());
    Ekf<3> f(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d H(std::cos(0.3 * k), std::sin(0.7 * k), 0.5);
      const double z = H.dot(truth) + 0.1 * rng.next();
      const auto u = f.update_scalar(z - H.dot(f.x()), H, 0.01, 1e9);
      nis += u.nis;
      ++shots;
    }
    nees += f.nees(truth);
  }
  const auto nees_b = chi2_mean_bounds(runs, 3), nis_b = chi2_mean_bounds(shots, 1);
  EXPECT_GT(nees / runs, nees_b.first);
  EXPECT_LT(nees / runs, nees_b.second);
  EXPECT_GT(nis / shots, nis_b.first);
  EXPECT_LT(nis / shots, nis_b.second);
}
