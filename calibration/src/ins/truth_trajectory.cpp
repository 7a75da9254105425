// A trajectory from a truth attitude and velocity (KF-GINS truth.nav; docs/calibration.md,
// "A trajectory from a truth attitude"): resample to a uniform step, differentiate, and rebuild what a perfect IMU
// would have measured: omega_ib^b = omega_nb^b + C_n^b (omega_ie^n + omega_en^n) and
// f^b = C_n^b (dv^n/dt + (2 omega_ie^n + omega_en^n) x v^n - g^n).
#include <cmath>
#include <fmt/core.h>

#include <Eigen/Geometry>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/trajectory.hpp"

namespace ramanbench::calibration {

namespace {
constexpr double k_wgs84_a_m = 6378137.0;
constexpr double k_wgs84_f = 1.0 / 298.257223563;

// Somigliana normal gravity with the free-air height correction (KF-GINS / Groves Ch. 2).
double normal_gravity(double lat_rad, double h_m) {
  const double s2 = std::sin(lat_rad) * std::sin(lat_rad);
  const double g0 = 9.7803253359 * (1 + 0.001931853 * s2) / std::sqrt(1 - 0.00669438 * s2);
  return g0 - 3.086e-6 * h_m;
}
}  // namespace

Result<Trajectory> trajectory_from_truth_nav(const std::vector<NavTruth>& nav, double step_s) {
  if (nav.size() < 3) return fail(Errc::invalid_argument, "truth: fewer than 3 records");
  if (!(step_s > 0)) return fail(Errc::invalid_argument, "truth: step must be positive");
  // Unwrap yaw so the interpolation and the derivative never cross the +-pi seam.
  std::vector<Eigen::Vector3d> rpy(nav.size());
  rpy[0] = nav[0].rpy_rad;
  for (std::size_t i = 1; i < nav.size(); ++i) {
    rpy[i] = nav[i].rpy_rad;
    rpy[i].z() = rpy[i - 1].z() + std::remainder(nav[i].rpy_rad.z() - rpy[i - 1].z(), k_two_pi);
  }
  struct Sample {
    double t, lat, h;
    Eigen::Vector3d v, rpy;
  };
  std::vector<Sample> u;
  std::size_t j = 0;
  for (double t = nav.front().t_s; t <= nav.back().t_s + 1e-9; t += step_s) {
    while (j + 2 < nav.size() && nav[j + 1].t_s < t) ++j;
    const double a = std::clamp((t - nav[j].t_s) / (nav[j + 1].t_s - nav[j].t_s), 0.0, 1.0);
    u.push_back({t, (1 - a) * nav[j].lat_rad + a * nav[j + 1].lat_rad, (1 - a) * nav[j].h_m + a * nav[j + 1].h_m,
                 (1 - a) * nav[j].vel_ned_mps + a * nav[j + 1].vel_ned_mps, (1 - a) * rpy[j] + a * rpy[j + 1]});
  }
  if (u.size() < 3) return fail(Errc::invalid_argument, "truth: shorter than two steps");
  const double e2 = k_wgs84_f * (2 - k_wgs84_f);
  Trajectory traj;
  for (std::size_t k = 1; k + 1 < u.size(); ++k) {
    const Sample& s = u[k];
    const double dt2 = u[k + 1].t - u[k - 1].t;
    const Eigen::Vector3d rpy_dot = (u[k + 1].rpy - u[k - 1].rpy) / dt2;
    const Eigen::Vector3d a_n = (u[k + 1].v - u[k - 1].v) / dt2;
    const double r = s.rpy.x(), p = s.rpy.y(), y = s.rpy.z();
    const Eigen::Vector3d omega_nb(rpy_dot.x() - rpy_dot.z() * std::sin(p),
                                   rpy_dot.y() * std::cos(r) + rpy_dot.z() * std::sin(r) * std::cos(p),
                                   -rpy_dot.y() * std::sin(r) + rpy_dot.z() * std::cos(r) * std::cos(p));
    const double sl = std::sin(s.lat), cl = std::cos(s.lat);
    const double rm = k_wgs84_a_m * (1 - e2) / std::pow(1 - e2 * sl * sl, 1.5);
    const double rn = k_wgs84_a_m / std::sqrt(1 - e2 * sl * sl);
    const Eigen::Vector3d w_ie(k_earth_rate_rad_s * cl, 0, -k_earth_rate_rad_s * sl);
    const Eigen::Vector3d w_en(s.v.y() / (rn + s.h), -s.v.x() / (rm + s.h), -s.v.y() * sl / cl / (rn + s.h));
    const Eigen::Matrix3d c_nb = euler_to_ctm(r, p, y);  // C_n^b
    const Eigen::Vector3d g_n(0, 0, normal_gravity(s.lat, s.h));
    traj.t_s.push_back(s.t);
    traj.omega_rad_s.push_back(omega_nb + c_nb * (w_ie + w_en));
    traj.f_mps2.push_back(c_nb * (a_n + (2 * w_ie + w_en).cross(s.v) - g_n));
    Eigen::Vector3d wrapped = s.rpy;
    wrapped.z() = std::remainder(wrapped.z(), k_two_pi);
    traj.rpy_rad.push_back(wrapped);
  }
  return traj;
}

}  // namespace ramanbench::calibration
