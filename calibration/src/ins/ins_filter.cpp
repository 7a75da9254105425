// 15-state INS/GNSS error-state EKF (see ins_filter.hpp). The error dynamics follow the
// phi-angle model of the KF-GINS algorithm document and Shin (2005), written out here from
// those equations: dr' = -w_en x dr + dtheta x v + dv;
// dv' = C df + f^n x phi - (2 w_ie + w_en) x dv + v x (2 dw_ie + dw_en) + dg;
// phi' = -w_in x phi + dw_in - C dw_ib.
// With scale factors (21 states), omega_raw = (1 + s_g) omega + b_g, so dw_ib = db_g +
// diag(omega) ds_g and df = db_a + diag(f) ds_a.
#include "ramanbench/calibration/ins/ins_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <fmt/core.h>

#include "ramanbench/calibration/ins/ins_mechanization.hpp"

namespace ramanbench::calibration::ins {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool finite(const NavState& s) {
  return std::isfinite(s.lat_rad) && std::isfinite(s.lon_rad) && std::isfinite(s.h_m) && finite(s.v_ned_m_s) &&
         s.q_bn.coeffs().allFinite();
}

// F X for the error dynamics' block pattern (zero blocks skipped; the bias blocks are diagonal).
template <int N>
InsCovarianceN<N> sparse_f_times(const InsCovarianceN<N>& f, const InsCovarianceN<N>& x) {
  InsCovarianceN<N> out;
  const auto rows = [&](int i) { return x.template middleRows<3>(i); };
  out.template middleRows<3>(k_pos_id) = f.template block<3, 3>(k_pos_id, k_pos_id) * rows(k_pos_id) + rows(k_vel_id);
  out.template middleRows<3>(k_vel_id) = f.template block<3, 3>(k_vel_id, k_pos_id) * rows(k_pos_id) +
                                         f.template block<3, 3>(k_vel_id, k_vel_id) * rows(k_vel_id) +
                                         f.template block<3, 3>(k_vel_id, k_att_id) * rows(k_att_id) +
                                         f.template block<3, 3>(k_vel_id, k_ba_id) * rows(k_ba_id);
  out.template middleRows<3>(k_att_id) = f.template block<3, 3>(k_att_id, k_pos_id) * rows(k_pos_id) +
                                         f.template block<3, 3>(k_att_id, k_vel_id) * rows(k_vel_id) +
                                         f.template block<3, 3>(k_att_id, k_att_id) * rows(k_att_id) +
                                         f.template block<3, 3>(k_att_id, k_bg_id) * rows(k_bg_id);
  out.template middleRows<3>(k_bg_id) = f(k_bg_id, k_bg_id) * rows(k_bg_id);
  out.template middleRows<3>(k_ba_id) = f(k_ba_id, k_ba_id) * rows(k_ba_id);
  if constexpr (N > k_ins_states) {
    out.template middleRows<3>(k_vel_id) += f.template block<3, 3>(k_vel_id, k_sa_id) * rows(k_sa_id);
    out.template middleRows<3>(k_att_id) += f.template block<3, 3>(k_att_id, k_sg_id) * rows(k_sg_id);
    out.template middleRows<3>(k_sg_id) = f(k_sg_id, k_sg_id) * rows(k_sg_id);
    out.template middleRows<3>(k_sa_id) = f(k_sa_id, k_sa_id) * rows(k_sa_id);
  }
  return out;
}

}  // namespace

template <int N>
InsFilterN<N>::InsFilterN(const InsFilterOptions& options, const NavState& initial, const ImuErrors& initial_errors,
                          const Covariance& p0)
    : options_(options), nav_(initial), errors_(initial_errors), p_(p0) {
  last_corrected_.t_s = initial.t_s;
}

template <int N>
typename InsFilterN<N>::Covariance InsFilterN<N>::error_dynamics() const {
  const double lat = nav_.lat_rad, h = nav_.h_m;
  const Eigen::Vector3d& v = nav_.v_ned_m_s;
  const Radii r = radii_of_curvature(lat);
  const double rmh = r.meridian_m + h, rnh = r.normal_m + h;
  const double tl = std::tan(lat), cl = std::cos(lat), sl = std::sin(lat);
  const double we = k_earth_rate_rad_s;
  const Eigen::Vector3d w_ie = earth_rate_ned(lat);
  const Eigen::Vector3d w_en = transport_rate_ned(lat, h, v);
  const Eigen::Matrix3d c_bn = nav_.q_bn.toRotationMatrix();
  const double dt = last_corrected_.dt_s;
  const Eigen::Vector3d f_n = dt > 0 ? Eigen::Vector3d(c_bn * last_corrected_.dvel_m_s / dt)
                                     : Eigen::Vector3d(0.0, 0.0, -normal_gravity_m_s2(lat, h));

  // d(w_en)/d(dv) and the position angle per metre of dr share one matrix.
  Eigen::Matrix3d m_v = Eigen::Matrix3d::Zero();
  m_v(0, 1) = 1.0 / rnh;
  m_v(1, 0) = -1.0 / rmh;
  m_v(2, 1) = -tl / rnh;
  // d(w_ie)/d(dr): latitude error dL = dr_N / (R_M + h).
  Eigen::Matrix3d ie_r = Eigen::Matrix3d::Zero();
  ie_r(0, 0) = -we * sl / rmh;
  ie_r(2, 0) = -we * cl / rmh;
  // d(w_en)/d(dr): latitude and height (dh = -dr_D) dependence; radius changes with L neglected.
  Eigen::Matrix3d en_r = Eigen::Matrix3d::Zero();
  en_r(0, 2) = v.y() / (rnh * rnh);
  en_r(1, 2) = -v.x() / (rmh * rmh);
  en_r(2, 0) = -v.y() / (rmh * rnh * cl * cl);
  en_r(2, 2) = -v.y() * tl / (rnh * rnh);

  Covariance f = Covariance::Zero();
  const Eigen::Matrix3d v_x = skew(v);
  f.template block<3, 3>(k_pos_id, k_pos_id) = -skew(w_en) - v_x * m_v;
  f.template block<3, 3>(k_pos_id, k_vel_id) = Eigen::Matrix3d::Identity();

  f.template block<3, 3>(k_vel_id, k_pos_id) = v_x * (2.0 * ie_r + en_r);
  f(k_vel_id + 2, k_pos_id + 2) += 2.0 * normal_gravity_m_s2(lat, h) / (std::sqrt(r.meridian_m * r.normal_m) + h);
  f.template block<3, 3>(k_vel_id, k_vel_id) = -skew(2.0 * w_ie + w_en) + v_x * m_v;
  f.template block<3, 3>(k_vel_id, k_att_id) = skew(f_n);
  f.template block<3, 3>(k_vel_id, k_ba_id) = c_bn;

  f.template block<3, 3>(k_att_id, k_pos_id) = ie_r + en_r;
  f.template block<3, 3>(k_att_id, k_vel_id) = m_v;
  f.template block<3, 3>(k_att_id, k_att_id) = -skew(w_ie + w_en);
  f.template block<3, 3>(k_att_id, k_bg_id) = -c_bn;

  const InsNoise& n = options_.noise;
  f.template block<3, 3>(k_bg_id, k_bg_id) = -Eigen::Matrix3d::Identity() / n.gyro_bias_tau_s;
  f.template block<3, 3>(k_ba_id, k_ba_id) = -Eigen::Matrix3d::Identity() / n.accel_bias_tau_s;
  if constexpr (N > k_ins_states) {
    const Eigen::Vector3d f_b = dt > 0 ? Eigen::Vector3d(last_corrected_.dvel_m_s / dt) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d w_b = dt > 0 ? Eigen::Vector3d(last_corrected_.dtheta_rad / dt) : Eigen::Vector3d::Zero();
    f.template block<3, 3>(k_vel_id, k_sa_id) = c_bn * f_b.asDiagonal();
    f.template block<3, 3>(k_att_id, k_sg_id) = -c_bn * w_b.asDiagonal();
    f.template block<3, 3>(k_sg_id, k_sg_id) = -Eigen::Matrix3d::Identity() / n.scale_tau_s;
    f.template block<3, 3>(k_sa_id, k_sa_id) = -Eigen::Matrix3d::Identity() / n.scale_tau_s;
  }
  return f;
}

template <int N>
Result<void> InsFilterN<N>::propagate(const ImuIncrement& raw) {
  if (!(raw.dt_s > 0.0) || !std::isfinite(raw.dt_s))
    return fail(Errc::invalid_argument,
                fmt::format("IMU t={:.4f} s: time step {} s is not positive", raw.t_s, raw.dt_s));
  if (!finite(raw.dtheta_rad) || !finite(raw.dvel_m_s))
    return fail(Errc::invalid_argument, fmt::format("IMU t={:.4f} s: non-finite increment", raw.t_s));

  ImuIncrement inc = raw;
  inc.dtheta_rad -= errors_.gyro_bias_rad_s * raw.dt_s;
  inc.dvel_m_s -= errors_.accel_bias_m_s2 * raw.dt_s;
  if constexpr (N > k_ins_states) {
    inc.dtheta_rad = inc.dtheta_rad.cwiseQuotient(Eigen::Vector3d::Ones() + errors_.gyro_scale);
    inc.dvel_m_s = inc.dvel_m_s.cwiseQuotient(Eigen::Vector3d::Ones() + errors_.accel_scale);
  }
  // A long gap makes the previous increment a poor neighbour for the two-sample terms.
  const ImuIncrement prev =
      last_corrected_.dt_s > 0 && raw.dt_s < 2.0 * last_corrected_.dt_s && last_corrected_.dt_s < 2.0 * raw.dt_s
          ? last_corrected_
          : ImuIncrement{};
  const NavState next = mechanize(nav_, prev, inc);
  if (!finite(next))
    return fail(Errc::numerical, fmt::format("IMU t={:.4f} s: mechanisation produced a non-finite state", raw.t_s));

  // Covariance with the error dynamics at the start of the interval, Phi = I + F dt and
  // Qd = Qc dt. Qc is diagonal because the noise is isotropic: C Q C^T = Q.
  last_corrected_ = inc;
  const Covariance f = error_dynamics();
  const InsNoise& n = options_.noise;
  Vector q;
  q.template segment<3>(k_pos_id).setZero();
  q.template segment<3>(k_vel_id).setConstant(n.vrw_m_s_per_sqrt_s * n.vrw_m_s_per_sqrt_s);
  q.template segment<3>(k_att_id).setConstant(n.arw_rad_per_sqrt_s * n.arw_rad_per_sqrt_s);
  q.template segment<3>(k_bg_id).setConstant(2.0 * n.gyro_bias_sigma_rad_s * n.gyro_bias_sigma_rad_s /
                                             n.gyro_bias_tau_s);
  q.template segment<3>(k_ba_id).setConstant(2.0 * n.accel_bias_sigma_m_s2 * n.accel_bias_sigma_m_s2 /
                                             n.accel_bias_tau_s);
  if constexpr (N > k_ins_states) {
    q.template segment<3>(k_sg_id).setConstant(2.0 * n.gyro_scale_sigma * n.gyro_scale_sigma / n.scale_tau_s);
    q.template segment<3>(k_sa_id).setConstant(2.0 * n.accel_scale_sigma * n.accel_scale_sigma / n.scale_tau_s);
  }
  // P' = Phi P Phi^T as A = P + dt F P, P' = A + dt (F A^T)^T, with F applied block by block:
  // exact, and about half the work of two dense 15x15 products.
  const Covariance a = p_ + raw.dt_s * sparse_f_times<N>(f, p_);
  Covariance p = a + raw.dt_s * sparse_f_times<N>(f, a.transpose()).transpose();
  p.diagonal() += q * raw.dt_s;
  p = 0.5 * (p + p.transpose()).eval();
  if (!p.allFinite())
    return fail(Errc::numerical, fmt::format("IMU t={:.4f} s: covariance became non-finite", raw.t_s));
  p_ = p;
  nav_ = next;
  return {};
}

template <int N>
Eigen::Vector3d InsFilterN<N>::corrected_rate_rad_s() const {
  return last_corrected_.dt_s > 0 ? Eigen::Vector3d(last_corrected_.dtheta_rad / last_corrected_.dt_s)
                                  : Eigen::Vector3d::Zero();
}

template <int N>
Eigen::Vector3d InsFilterN<N>::corrected_force_m_s2() const {
  return last_corrected_.dt_s > 0 ? Eigen::Vector3d(last_corrected_.dvel_m_s / last_corrected_.dt_s)
                                  : Eigen::Vector3d::Zero();
}

template <int N>
Geodetic InsFilterN<N>::antenna_position() const {
  const Eigen::Vector3d lever_n = nav_.q_bn * options_.antenna_lever_b_m;
  return geodetic_offset(Geodetic{nav_.lat_rad, nav_.lon_rad, nav_.h_m}, lever_n);
}

template <int N>
Eigen::Vector3d InsFilterN<N>::antenna_velocity_ned_m_s() const {
  const Eigen::Matrix3d c_bn = nav_.q_bn.toRotationMatrix();
  const Eigen::Vector3d w_in =
      earth_rate_ned(nav_.lat_rad) + transport_rate_ned(nav_.lat_rad, nav_.h_m, nav_.v_ned_m_s);
  const Eigen::Vector3d& l = options_.antenna_lever_b_m;
  return nav_.v_ned_m_s + c_bn * corrected_rate_rad_s().cross(l) - w_in.cross(c_bn * l);
}

template <int N>
Result<UpdateReport> InsFilterN<N>::update_position(const GnssPositionFix& fix) {
  const Geodetic ant = antenna_position();
  const Eigen::Vector3d dz = geodetic_difference_ned_m(ant.lat_rad, ant.lon_rad, ant.h_m, fix.antenna.lat_rad,
                                                       fix.antenna.lon_rad, fix.antenna.h_m);
  Eigen::Matrix<double, 3, N> h = Eigen::Matrix<double, 3, N>::Zero();
  h.template block<3, 3>(0, k_pos_id) = Eigen::Matrix3d::Identity();
  h.template block<3, 3>(0, k_att_id) = skew(nav_.q_bn * options_.antenna_lever_b_m);
  const Eigen::Matrix3d r = fix.sigma_ned_m.cwiseAbs2().asDiagonal();
  return this->template update<3>(dz, h, r);
}

template <int N>
Result<UpdateReport> InsFilterN<N>::update_velocity(const GnssVelocityFix& fix) {
  const Eigen::Vector3d dz = antenna_velocity_ned_m_s() - fix.v_ned_m_s;
  const Eigen::Matrix3d c_bn = nav_.q_bn.toRotationMatrix();
  const Eigen::Vector3d& l = options_.antenna_lever_b_m;
  const Eigen::Vector3d w_in =
      earth_rate_ned(nav_.lat_rad) + transport_rate_ned(nav_.lat_rad, nav_.h_m, nav_.v_ned_m_s);
  Eigen::Matrix<double, 3, N> h = Eigen::Matrix<double, 3, N>::Zero();
  h.template block<3, 3>(0, k_vel_id) = Eigen::Matrix3d::Identity();
  h.template block<3, 3>(0, k_att_id) = skew(c_bn * corrected_rate_rad_s().cross(l)) - skew(w_in) * skew(c_bn * l);
  h.template block<3, 3>(0, k_bg_id) = -c_bn * skew(l);
  if constexpr (N > k_ins_states)
    h.template block<3, 3>(0, k_sg_id) = -c_bn * skew(l) * corrected_rate_rad_s().asDiagonal();
  const Eigen::Matrix3d r = fix.sigma_ned_m_s.cwiseAbs2().asDiagonal();
  return this->template update<3>(dz, h, r);
}

template <int N>
Result<UpdateReport> InsFilterN<N>::update_nonholonomic(double sigma_m_s) {
  // v_b_hat = C_hat^T v_hat = v_b + C^T dv - C^T (v x) phi to first order.
  const Eigen::Matrix3d c_nb = nav_.q_bn.conjugate().toRotationMatrix();
  const Eigen::Vector3d v_b = c_nb * nav_.v_ned_m_s;
  Eigen::Matrix<double, 3, N> h3 = Eigen::Matrix<double, 3, N>::Zero();
  h3.template block<3, 3>(0, k_vel_id) = c_nb;
  h3.template block<3, 3>(0, k_att_id) = -c_nb * skew(nav_.v_ned_m_s);
  const Eigen::Matrix<double, 2, 1> dz(v_b.y(), v_b.z());
  const Eigen::Matrix<double, 2, N> h = h3.template bottomRows<2>();
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * sigma_m_s * sigma_m_s;
  return this->template update<2>(dz, h, r);
}

template <int N>
template <int M>
Result<UpdateReport> InsFilterN<N>::update(const Eigen::Matrix<double, M, 1>& dz, const Eigen::Matrix<double, M, N>& h,
                                           const Eigen::Matrix<double, M, M>& r) {
  if (!dz.allFinite() || !r.allFinite())
    return fail(Errc::invalid_argument, fmt::format("GNSS update at t={:.4f} s: non-finite measurement", nav_.t_s));
  const Eigen::Matrix<double, N, M> pht = p_ * h.transpose();
  const Eigen::Matrix<double, M, M> s = h * pht + r;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(s);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all())
    return fail(Errc::numerical,
                fmt::format("GNSS update at t={:.4f} s: innovation covariance not positive", nav_.t_s));
  UpdateReport rep;
  rep.dim = M;
  rep.nis = dz.dot(ldlt.solve(dz));
  if (options_.nis_gate > 0 && rep.nis > options_.nis_gate) {
    rep.rejected = true;
    return rep;
  }
  const Eigen::Matrix<double, N, M> k = ldlt.solve(pht.transpose()).transpose();
  const Vector dx = k * dz;
  // Joseph form keeps P symmetric positive semi-definite with a gain that is not optimal
  // to the last bit (rounding, gated or reset updates).
  const Covariance i_kh = Covariance::Identity() - k * h;
  Covariance p = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();
  p = 0.5 * (p + p.transpose()).eval();
  if (!dx.allFinite() || !p.allFinite())
    return fail(Errc::numerical, fmt::format("GNSS update at t={:.4f} s: non-finite correction", nav_.t_s));
  p_ = p;
  feedback(dx);
  return rep;
}

template <int N>
void InsFilterN<N>::feedback(const Vector& dx) {
  const Geodetic corrected =
      geodetic_offset(Geodetic{nav_.lat_rad, nav_.lon_rad, nav_.h_m}, -dx.template segment<3>(k_pos_id));
  nav_.lat_rad = corrected.lat_rad;
  nav_.lon_rad = corrected.lon_rad;
  nav_.h_m = corrected.h_m;
  nav_.v_ned_m_s -= dx.template segment<3>(k_vel_id);
  // C = (I + phi x) C_hat, applied as an exact rotation.
  nav_.q_bn = (quat_from_rotvec(dx.template segment<3>(k_att_id)) * nav_.q_bn).normalized();
  errors_.gyro_bias_rad_s += dx.template segment<3>(k_bg_id);
  errors_.accel_bias_m_s2 += dx.template segment<3>(k_ba_id);
  if constexpr (N > k_ins_states) {
    errors_.gyro_scale += dx.template segment<3>(k_sg_id);
    errors_.accel_scale += dx.template segment<3>(k_sa_id);
  }
}

template class InsFilterN<k_ins_states>;
template class InsFilterN<k_ins_states_scale>;

}  // namespace ramanbench::calibration::ins
