// The INS/GNSS filter on a simulated drive with known truth: the truth comes from perfect
// increments through the mechanisation; the filter gets them with white noise and constant
// biases drawn from its own model, plus noisy GNSS antenna fixes. Monte Carlo NEES of
// position, velocity and attitude must sit inside the chi-square band; biases must converge.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "ramanbench/calibration/ins/ins_filter.hpp"
#include "ramanbench/calibration/ins/ins_mechanization.hpp"

namespace ramanbench::calibration::ins {
namespace {

struct Sim {
  std::vector<NavState> truth;
  std::vector<ImuIncrement> perfect;
};

// 120 s: 10 s still, then speed and yaw rate vary smoothly (a weaving car at up to ~15 m/s).
Sim simulate(double dt) {
  Sim sim;
  NavState s;
  s.lat_rad = 40.1 * k_deg;
  s.lon_rad = -105.1 * k_deg;
  s.h_m = 1600;
  s.q_bn = Eigen::Quaterniond(dcm_bn_from_euler(0.0, 0.0, 0.7));
  sim.truth.push_back(s);
  ImuIncrement prev;
  const int n = static_cast<int>(120.0 / dt);
  for (int k = 1; k <= n; ++k) {
    const double t = (k - 0.5) * dt;
    const double tm = std::max(0.0, t - 10.0);
    const double accel = tm > 0 ? 1.5 * std::sin(2 * k_pi * tm / 40.0) + 0.3 : 0.0;
    const double yaw_rate = tm > 0 ? 0.15 * std::sin(2 * k_pi * tm / 17.0) : 0.0;
    const double pitch_rate = tm > 0 ? 0.02 * std::sin(2 * k_pi * tm / 9.0) : 0.0;
    const Eigen::Matrix3d c_bn = s.q_bn.toRotationMatrix();
    const Eigen::Vector3d v_b = c_bn.transpose() * s.v_ned_m_s;
    const Eigen::Vector3d w_in = earth_rate_ned(s.lat_rad) + transport_rate_ned(s.lat_rad, s.h_m, s.v_ned_m_s);
    const Eigen::Vector3d w_nb(0.0, pitch_rate, yaw_rate);
    // Specific force for forward acceleration plus the centripetal term of the turn.
    const Eigen::Vector3d a_b(accel, yaw_rate * v_b.x(), -pitch_rate * v_b.x());
    const Eigen::Vector3d g_n(0, 0, normal_gravity_m_s2(s.lat_rad, s.h_m));
    const Eigen::Vector3d cor =
        (2 * earth_rate_ned(s.lat_rad) + transport_rate_ned(s.lat_rad, s.h_m, s.v_ned_m_s)).cross(s.v_ned_m_s);
    ImuIncrement inc;
    inc.t_s = k * dt;
    inc.dt_s = dt;
    inc.dtheta_rad = (w_nb + c_bn.transpose() * w_in) * dt;
    inc.dvel_m_s = (a_b + c_bn.transpose() * (cor - g_n)) * dt;
    s = mechanize(s, k == 1 ? inc : prev, inc);
    prev = inc;
    sim.truth.push_back(s);
    sim.perfect.push_back(inc);
  }
  return sim;
}

Eigen::Matrix<double, 9, 1> nav_error(const NavState& est, const NavState& tru) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = geodetic_difference_ned_m(est.lat_rad, est.lon_rad, est.h_m, tru.lat_rad, tru.lon_rad, tru.h_m);
  e.segment<3>(3) = est.v_ned_m_s - tru.v_ned_m_s;
  // C_hat = (I - phi x) C  =>  phi = -log(C_hat C^T).
  const Eigen::AngleAxisd aa(est.q_bn * tru.q_bn.conjugate());
  e.segment<3>(6) = -aa.angle() * aa.axis();
  return e;
}

struct McResult {
  double mean_nees = 0;
  int epochs = 0;
  double bias_z_err_sigmas = 0;
  // 21 states: per run and axis, |s_hat - s| / sigma for gyro (0-2) and accelerometer (3-5)
  // scale factors, and the final sigma over the prior sigma.
  std::vector<std::array<double, 6>> scale_err_sigmas;
  std::array<double, 6> scale_sigma_ratio{};
};

// N = 21 injects scale errors drawn from the filter's prior: raw = (1 + s) true + b + noise.
template <int N>
McResult monte_carlo(int runs, unsigned seed) {
  const double dt = 0.02;  // 50 Hz keeps the Monte Carlo short under the sanitizers
  const Sim sim = simulate(dt);
  InsFilterOptions opt;
  opt.noise = InsNoise{2e-4, 3e-3, 1e-4, 5e-3, 1000.0, 1000.0};
  opt.antenna_lever_b_m = Eigen::Vector3d(0.8, -0.3, -1.2);
  const Eigen::Vector3d lever = opt.antenna_lever_b_m;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn3 = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  const double sp = 0.5, sv = 0.05, sa = 0.5 * k_deg;
  const double sbg = opt.noise.gyro_bias_sigma_rad_s, sba = opt.noise.accel_bias_sigma_m_s2;
  const double ss = 5e-3;  // scale-factor prior and Gauss-Markov sigma
  opt.noise.gyro_scale_sigma = opt.noise.accel_scale_sigma = ss;
  opt.noise.scale_tau_s = 1000.0;
  using Cov = typename InsFilterN<N>::Covariance;
  Cov p0 = Cov::Zero();
  p0.diagonal().template head<15>() << sp * sp, sp * sp, sp * sp, sv * sv, sv * sv, sv * sv, sa * sa, sa * sa,
      4 * sa * sa, sbg * sbg, sbg * sbg, sbg * sbg, sba * sba, sba * sba, sba * sba;
  if constexpr (N > k_ins_states) p0.diagonal().template tail<6>().setConstant(ss * ss);
  McResult out;
  double sum = 0;
  for (int r = 0; r < runs; ++r) {
    const Eigen::Vector3d bg = sbg * randn3(), ba = sba * randn3();
    const Eigen::Vector3d sg = N > k_ins_states ? Eigen::Vector3d(ss * randn3()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d sacc = N > k_ins_states ? Eigen::Vector3d(ss * randn3()) : Eigen::Vector3d::Zero();
    NavState init = sim.truth.front();
    const Eigen::Vector3d dr = sp * randn3();
    const Geodetic g = geodetic_offset(Geodetic{init.lat_rad, init.lon_rad, init.h_m}, dr);
    init.lat_rad = g.lat_rad;
    init.lon_rad = g.lon_rad;
    init.h_m = g.h_m;
    init.v_ned_m_s += sv * randn3();
    Eigen::Vector3d phi = sa * randn3();
    phi.z() *= 2;
    init.q_bn = (quat_from_rotvec(-phi) * init.q_bn).normalized();
    InsFilterN<N> f(opt, init, ImuErrors{}, p0);
    const double arw = opt.noise.arw_rad_per_sqrt_s, vrw = opt.noise.vrw_m_s_per_sqrt_s;
    for (std::size_t k = 0; k < sim.perfect.size(); ++k) {
      ImuIncrement m = sim.perfect[k];
      m.dtheta_rad += sg.cwiseProduct(m.dtheta_rad) + bg * dt + arw * std::sqrt(dt) * randn3();
      m.dvel_m_s += sacc.cwiseProduct(m.dvel_m_s) + ba * dt + vrw * std::sqrt(dt) * randn3();
      EXPECT_TRUE(f.propagate(m));
      if ((k + 1) % 50 != 0) continue;  // 1 Hz GNSS
      const NavState& tru = sim.truth[k + 1];
      const double t = tru.t_s;
      if (t > 15) {  // NEES before the update: prediction consistency
        const auto e = nav_error(f.nav(), tru);
        const Eigen::Matrix<double, 9, 9> p = f.covariance().template topLeftCorner<9, 9>();
        sum += e.dot(p.ldlt().solve(e));
        ++out.epochs;
      }
      const Geodetic ant =
          geodetic_offset(Geodetic{tru.lat_rad, tru.lon_rad, tru.h_m}, tru.q_bn * lever + 0.05 * randn3());
      EXPECT_TRUE(f.update_position(GnssPositionFix{ant, Eigen::Vector3d::Constant(0.05)}));
      const Eigen::Vector3d w_b = sim.perfect[k].dtheta_rad / dt;
      const Eigen::Vector3d w_in =
          earth_rate_ned(tru.lat_rad) + transport_rate_ned(tru.lat_rad, tru.h_m, tru.v_ned_m_s);
      const Eigen::Vector3d v_ant = tru.v_ned_m_s + tru.q_bn * w_b.cross(lever) - w_in.cross(tru.q_bn * lever);
      EXPECT_TRUE(f.update_velocity(GnssVelocityFix{v_ant + 0.03 * randn3(), Eigen::Vector3d::Constant(0.03)}));
    }
    out.bias_z_err_sigmas += std::abs(f.imu_errors().gyro_bias_rad_s.z() - bg.z()) /
                             std::sqrt(f.covariance()(k_bg_id + 2, k_bg_id + 2)) / runs;
    if constexpr (N > k_ins_states) {
      std::array<double, 6> e{};
      for (int i = 0; i < 3; ++i) {
        const double sd_g = std::sqrt(f.covariance()(k_sg_id + i, k_sg_id + i));
        const double sd_a = std::sqrt(f.covariance()(k_sa_id + i, k_sa_id + i));
        e[static_cast<std::size_t>(i)] = std::abs(f.imu_errors().gyro_scale[i] - sg[i]) / sd_g;
        e[static_cast<std::size_t>(i) + 3] = std::abs(f.imu_errors().accel_scale[i] - sacc[i]) / sd_a;
        out.scale_sigma_ratio[static_cast<std::size_t>(i)] += sd_g / ss / runs;
        out.scale_sigma_ratio[static_cast<std::size_t>(i) + 3] += sd_a / ss / runs;
      }
      out.scale_err_sigmas.push_back(e);
    }
  }
  out.mean_nees = sum / out.epochs;
  return out;
}

TEST(InsFilter, MonteCarloNeesInsideChiSquareBounds) {
  const McResult r = monte_carlo<k_ins_states>(6, 42);
  // 6 runs x 105 epochs of a 9-dof NEES: the mean is 9 for a consistent filter; epochs are
  // correlated in time, so the band is wider than the independent-sample one.
  std::printf("mean NEES %.2f over %d epochs, |gyro z bias error| %.2f sigma\n", r.mean_nees, r.epochs,
              r.bias_z_err_sigmas);
  EXPECT_GT(r.mean_nees, 9 * 0.6);
  EXPECT_LT(r.mean_nees, 9 * 1.5);
  EXPECT_LT(r.bias_z_err_sigmas, 2.0);
}

TEST(InsFilter, ScaleFactorStatesEstimateInjectedScaleErrors) {
  const McResult r = monte_carlo<k_ins_states_scale>(6, 43);
  std::printf("21 states: mean NEES %.2f over %d epochs, |gyro z bias error| %.2f sigma\n", r.mean_nees, r.epochs,
              r.bias_z_err_sigmas);
  EXPECT_GT(r.mean_nees, 9 * 0.6);
  EXPECT_LT(r.mean_nees, 9 * 1.5);
  EXPECT_LT(r.bias_z_err_sigmas, 2.0);
  const char* names[] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  for (std::size_t i = 0; i < 6; ++i) {
    double worst = 0;
    for (const auto& e : r.scale_err_sigmas) worst = std::max(worst, e[i]);
    std::printf("  %s scale: worst error %.2f sigma, final sigma %.3f of the prior\n", names[i], worst,
                r.scale_sigma_ratio[i]);
    EXPECT_LT(worst, 3.0) << names[i];
  }
  // The weave turns about z and accelerates along x, and gravity loads z: those scale
  // factors must be learnt, not just left at their prior.
  EXPECT_LT(r.scale_sigma_ratio[2], 0.5);  // gyro z
  EXPECT_LT(r.scale_sigma_ratio[3], 0.5);  // accel x
  EXPECT_LT(r.scale_sigma_ratio[5], 0.5);  // accel z
}

TEST(InsFilter, RejectsBadIncrementsWithoutChangingState) {
  InsFilter f(InsFilterOptions{}, NavState{}, ImuErrors{}, InsCovariance::Identity());
  ImuIncrement bad;
  bad.t_s = 1;
  bad.dt_s = 0.0;
  EXPECT_FALSE(f.propagate(bad));
  bad.dt_s = 0.01;
  bad.dvel_m_s.x() = std::nan("");
  const auto r = f.propagate(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("non-finite"), std::string::npos);
  EXPECT_TRUE(f.nav().v_ned_m_s.allFinite());
  GnssPositionFix fix;
  fix.antenna.h_m = std::nan("");
  EXPECT_FALSE(f.update_position(fix));
  EXPECT_TRUE(f.covariance().allFinite());
}

TEST(InsFilter, VelocityMeasurementJacobianMatchesFiniteDifferences) {
  // Perturb the true state along each error direction and compare the predicted antenna
  // velocity change with H dx (phi-angle convention, bias enters through the corrected rate).
  InsFilterOptions opt;
  opt.antenna_lever_b_m = Eigen::Vector3d(1.0, -0.5, -1.5);
  NavState s;
  s.lat_rad = 0.7;
  s.h_m = 100;
  s.v_ned_m_s = Eigen::Vector3d(10, 3, 0.2);
  s.q_bn = Eigen::Quaterniond(dcm_bn_from_euler(0.1, 0.05, 1.0));
  ImuIncrement inc;
  inc.t_s = 0.01;
  inc.dt_s = 0.01;
  inc.dtheta_rad = Eigen::Vector3d(0.1, -0.2, 0.3) * 0.01;
  inc.dvel_m_s = Eigen::Vector3d(0.5, 0.2, -9.8) * 0.01;
  InsFilter base(opt, s, ImuErrors{}, InsCovariance::Identity() * 1e-6);
  ASSERT_TRUE(base.propagate(inc));
  const Eigen::Vector3d v0 = base.antenna_velocity_ned_m_s();
  // Attitude: the estimate is C_hat = (I - phi x) C, so a state rotated by -phi.
  const double eps = 1e-6;
  for (int i = 0; i < 3; ++i) {
    NavState p = base.nav();
    Eigen::Vector3d phi = Eigen::Vector3d::Zero();
    phi[i] = eps;
    p.q_bn = quat_from_rotvec(-phi) * p.q_bn;
    InsFilter pert = base;
    pert.set_nav(p);
    const Eigen::Vector3d dv = (pert.antenna_velocity_ned_m_s() - v0) / eps;
    const Eigen::Matrix3d c = base.nav().q_bn.toRotationMatrix();
    const Eigen::Vector3d w = base.corrected_rate_rad_s();
    const Eigen::Vector3d w_in = earth_rate_ned(p.lat_rad) + transport_rate_ned(p.lat_rad, p.h_m, p.v_ned_m_s);
    const Eigen::Matrix3d h = skew(c * w.cross(opt.antenna_lever_b_m)) - skew(w_in) * skew(c * opt.antenna_lever_b_m);
    EXPECT_NEAR((dv - h.col(i)).norm(), 0.0, 1e-5) << "phi " << i;
  }
}

}  // namespace
}  // namespace ramanbench::calibration::ins
