// The reference-trajectory run (see ins_pipeline.hpp). Alignment: the vehicle stands still
// at the start, so the mean specific force levels the IMU and the mean rate seeds the gyro
// bias; the heading is unobservable until the vehicle moves and is then taken from the GNSS
// course (forward motion, no sideslip assumed), rows before that get the same yaw shift.
#include "ramanbench/calibration/ins/ins_pipeline.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/core.h>

namespace ramanbench::calibration::ins {
namespace {

bool parse_num(std::string_view s, double& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

double horizontal_speed(const GnssEpoch& e) { return std::hypot(e.v_ned_m_s.x(), e.v_ned_m_s.y()); }

// Velocities from position differences when the file has none.
void fill_velocities(std::vector<GnssEpoch>& g) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i].has_velocity) continue;
    const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < g.size() ? i + 1 : i;
    if (a == b) continue;
    const double dt = g[b].t_s - g[a].t_s;
    g[i].v_ned_m_s =
        geodetic_difference_ned_m(g[b].lat_rad, g[b].lon_rad, g[b].h_m, g[a].lat_rad, g[a].lon_rad, g[a].h_m) / dt;
    g[i].sigma_v_ned_m_s = Eigen::Vector3d::Constant(0.2);
  }
}

template <int N>
TrajectoryRow make_row(const InsFilterN<N>& f) {
  const NavState& s = f.nav();
  TrajectoryRow r;
  r.t_s = s.t_s;
  r.omega_b_rad_s = f.corrected_rate_rad_s();
  r.f_b_m_s2 = f.corrected_force_m_s2();
  r.euler_rad = euler_from_dcm_bn(s.q_bn.toRotationMatrix());
  r.lat_rad = s.lat_rad;
  r.lon_rad = s.lon_rad;
  r.h_m = s.h_m;
  r.v_ned_m_s = s.v_ned_m_s;
  r.gyro_bias_rad_s = f.imu_errors().gyro_bias_rad_s;
  r.accel_bias_m_s2 = f.imu_errors().accel_bias_m_s2;
  const auto& p = f.covariance();
  r.gyro_bias_sigma_rad_s = p.diagonal().template segment<3>(k_bg_id).cwiseSqrt();
  r.accel_bias_sigma_m_s2 = p.diagonal().template segment<3>(k_ba_id).cwiseSqrt();
  return r;
}

int outage_index(double t_rel_s, std::span<const Outage> outages) {
  for (std::size_t i = 0; i < outages.size(); ++i)
    if (t_rel_s >= outages[i].start_s && t_rel_s < outages[i].start_s + outages[i].duration_s)
      return static_cast<int>(i);
  return -1;
}

}  // namespace

Result<Outage> parse_outage(std::string_view text) {
  const auto colon = text.find(':');
  Outage o;
  if (colon == std::string_view::npos || !parse_num(text.substr(0, colon), o.start_s) ||
      !parse_num(text.substr(colon + 1), o.duration_s) || !(o.duration_s > 0) || !(o.start_s >= 0) ||
      !std::isfinite(o.start_s) || !std::isfinite(o.duration_s))
    return fail(Errc::invalid_argument,
                fmt::format("--outage '{}': expected START:DURATION in seconds (START >= 0, DURATION > 0)", text));
  return o;
}

namespace {

// The filter loop of run_ins for the 15- or the 21-state filter (everything after alignment).
template <int N>
Result<InsRun> run_filter(InsRun run, std::span<const ImuRecord> imu, const std::vector<GnssEpoch>& gnss,
                          const InsConfig& cfg, std::span<const Outage> outages, const InsRunOptions& options,
                          NavState nav, const ImuErrors& errors, const GnssEpoch& g0, const Eigen::Matrix3d& c_mount,
                          const Eigen::Vector3d& lever_b, double t0, double offset, double dt_nominal) {
  using Covariance = typename InsFilterN<N>::Covariance;
  Covariance p = Covariance::Zero();
  const double rp = cfg.init_roll_pitch_sigma_deg * k_deg;
  p.diagonal().template segment<3>(k_pos_id) = g0.sigma_ned_m.cwiseMax(cfg.gnss_pos_sigma_floor_m).cwiseAbs2();
  p.diagonal().template segment<3>(k_vel_id).setConstant(0.1 * 0.1);
  p.diagonal().template segment<3>(k_att_id) = Eigen::Vector3d(rp * rp, rp * rp, k_pi * k_pi);
  p.diagonal().template segment<3>(k_bg_id).setConstant(cfg.init_gyro_bias_sigma_rad_s *
                                                        cfg.init_gyro_bias_sigma_rad_s);
  p.diagonal().template segment<3>(k_ba_id).setConstant(cfg.init_accel_bias_sigma_m_s2 *
                                                        cfg.init_accel_bias_sigma_m_s2);
  if constexpr (N > k_ins_states) {
    p.diagonal().template segment<3>(k_sg_id).setConstant(cfg.init_gyro_scale_sigma * cfg.init_gyro_scale_sigma);
    p.diagonal().template segment<3>(k_sa_id).setConstant(cfg.init_accel_scale_sigma * cfg.init_accel_scale_sigma);
  }

  InsFilterOptions fo;
  fo.noise = cfg.noise;
  fo.antenna_lever_b_m = lever_b;
  fo.nis_gate = cfg.nis_gate;
  InsFilterN<N> filter(fo, nav, errors, p);

  if (options.keep_rows) run.rows.reserve(imu.size());
  bool heading_known = false;
  std::size_t gi = 0;
  while (gi < gnss.size() && gnss[gi].t_s < t0) {
    ++run.stats.gnss_outside_imu;
    ++gi;
  }
  double nis_sum = 0;
  int nis_n = 0;
  double t_prev = imu.front().t_s;
  double next_nhc_t = t0;
  if (options.keep_rows) {
    // The first sample has no interval yet: report its own bias-corrected readings.
    TrajectoryRow first = make_row(filter);
    first.omega_b_rad_s = c_mount * imu.front().gyro_rad_s - errors.gyro_bias_rad_s;
    first.f_b_m_s2 = c_mount * imu.front().accel_m_s2 - errors.accel_bias_m_s2;
    run.rows.push_back(first);
  }
  run.stats.imu_samples = 1;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const ImuRecord& r = imu[k];
    const double dt = r.t_s - t_prev;
    if (!(dt > 0)) {
      ++run.stats.imu_repeats_skipped;
      continue;
    }
    if (dt > cfg.max_imu_gap_s)
      return fail(Errc::invalid_argument, fmt::format("IMU line {}: time jumps by {:.3f} s at t={:.4f} (limit "
                                                      "max_imu_gap_s = {} s)",
                                                      r.line, dt, r.t_s, cfg.max_imu_gap_s));
    if (dt > 1.5 * dt_nominal) ++run.stats.imu_irregular_steps;
    t_prev = r.t_s;
    ++run.stats.imu_samples;
    ImuIncrement inc;
    inc.t_s = r.t_s + offset;
    inc.dt_s = dt;
    inc.dtheta_rad = c_mount * r.gyro_rad_s * dt;
    inc.dvel_m_s = c_mount * r.accel_m_s2 * dt;
    if (auto ok = filter.propagate(inc); !ok) return tl::unexpected(ok.error());
    if (heading_known && cfg.nhc_sigma_m_s > 0 && inc.t_s >= next_nhc_t) {
      next_nhc_t = inc.t_s + cfg.nhc_interval_s;
      auto rep = filter.update_nonholonomic(cfg.nhc_sigma_m_s);
      if (!rep) return tl::unexpected(rep.error());
    }

    for (; gi < gnss.size() && gnss[gi].t_s <= inc.t_s; ++gi) {
      const GnssEpoch& g = gnss[gi];
      // Move the fix to the IMU epoch (at most one IMU step) with its own velocity.
      const double lag = inc.t_s - g.t_s;
      const Geodetic ant = geodetic_offset(Geodetic{g.lat_rad, g.lon_rad, g.h_m}, g.v_ned_m_s * lag);
      const int o = outage_index(g.t_s - (run.t_first_imu_tag_s + offset), outages);
      if (o >= 0) {
        WithheldFix w;
        w.t_s = g.t_s;
        w.outage = o;
        w.fixed = g.quality == 1;
        const Geodetic a = filter.antenna_position();
        w.pos_err_ned_m = geodetic_difference_ned_m(a.lat_rad, a.lon_rad, a.h_m, ant.lat_rad, ant.lon_rad, ant.h_m);
        w.vel_err_ned_m_s = filter.antenna_velocity_ned_m_s() - g.v_ned_m_s;
        w.pos_sigma_ned_m = filter.covariance().diagonal().template segment<3>(k_pos_id).cwiseSqrt();
        run.withheld.push_back(w);
        ++run.stats.gnss_withheld;
        continue;
      }
      const double speed = horizontal_speed(g);
      if (!heading_known && speed >= cfg.heading_speed_m_s) {
        // Heading from the course: rotate about the local vertical, keep roll and pitch,
        // restart position, velocity and yaw from GNSS, and forget their correlations.
        NavState s = filter.nav();
        const double yaw_ins = euler_from_dcm_bn(s.q_bn.toRotationMatrix()).z();
        const double delta = wrap_pi(std::atan2(g.v_ned_m_s.y(), g.v_ned_m_s.x()) - yaw_ins);
        s.q_bn = (quat_from_rotvec(Eigen::Vector3d(0.0, 0.0, delta)) * s.q_bn).normalized();
        const Geodetic pi = geodetic_offset(ant, -(s.q_bn * lever_b));
        s.lat_rad = pi.lat_rad;
        s.lon_rad = pi.lon_rad;
        s.h_m = pi.h_m;
        s.v_ned_m_s = g.v_ned_m_s;
        Covariance pc = filter.covariance();
        for (int i : {k_pos_id, k_pos_id + 1, k_pos_id + 2, k_vel_id, k_vel_id + 1, k_vel_id + 2, k_att_id + 2}) {
          pc.row(i).setZero();
          pc.col(i).setZero();
        }
        const double ys = cfg.init_yaw_sigma_deg * k_deg;
        pc.diagonal().template segment<3>(k_pos_id) = g.sigma_ned_m.cwiseMax(cfg.float_pos_sigma_m).cwiseAbs2();
        pc.diagonal().template segment<3>(k_vel_id) =
            g.sigma_v_ned_m_s.cwiseMax(cfg.gnss_vel_sigma_floor_m_s).cwiseAbs2();
        pc(k_att_id + 2, k_att_id + 2) = ys * ys;
        filter.set_nav(s);
        filter.set_covariance(pc);
        heading_known = true;
        run.stats.heading_t_s = g.t_s;
        run.stats.heading_correction_rad = delta;
        if (options.keep_rows)
          for (TrajectoryRow& row : run.rows) row.euler_rad.z() = wrap_pi(row.euler_rad.z() + delta);
        continue;
      }
      if (!heading_known && speed > cfg.static_speed_m_s) {
        ++run.stats.gnss_waiting_for_heading;
        continue;
      }
      Eigen::Vector3d sigma = g.sigma_ned_m.cwiseMax(cfg.gnss_pos_sigma_floor_m);
      if (g.quality != 1) {
        if (!cfg.use_float_fixes) {
          ++run.stats.gnss_float_dropped;
          continue;
        }
        sigma = sigma.cwiseMax(cfg.float_pos_sigma_m);
        ++run.stats.gnss_float_used;
      }
      auto rep = filter.update_position(GnssPositionFix{ant, sigma});
      if (!rep) return tl::unexpected(rep.error());
      if (rep->rejected) {
        ++run.stats.gnss_rejected;
        continue;
      }
      nis_sum += rep->nis;
      ++nis_n;
      ++run.stats.gnss_used;
      if (cfg.use_gnss_velocity && g.has_velocity) {
        const Eigen::Vector3d sv = g.sigma_v_ned_m_s.cwiseMax(cfg.gnss_vel_sigma_floor_m_s);
        auto vrep = filter.update_velocity(GnssVelocityFix{g.v_ned_m_s, sv});
        if (!vrep) return tl::unexpected(vrep.error());
      }
    }
    if (options.keep_rows) run.rows.push_back(make_row(filter));
  }
  run.stats.gnss_outside_imu += static_cast<int>(gnss.size() - gi);
  run.stats.nis_pos_mean = nis_n > 0 ? nis_sum / nis_n : 0.0;
  if (!heading_known)
    return fail(Errc::invalid_argument, fmt::format("alignment: the GNSS speed never reached heading_speed_m_s = {} "
                                                    "m/s, so the heading is unknown",
                                                    cfg.heading_speed_m_s));
  run.states = N;
  run.final_errors = filter.imu_errors();
  const auto sd = filter.covariance().diagonal().cwiseSqrt().eval();
  run.final_errors_sigma.gyro_bias_rad_s = sd.template segment<3>(k_bg_id);
  run.final_errors_sigma.accel_bias_m_s2 = sd.template segment<3>(k_ba_id);
  if constexpr (N > k_ins_states) {
    run.final_errors_sigma.gyro_scale = sd.template segment<3>(k_sg_id);
    run.final_errors_sigma.accel_scale = sd.template segment<3>(k_sa_id);
  }
  return run;
}

}  // namespace

Result<InsRun> run_ins(std::span<const ImuRecord> imu, std::vector<GnssEpoch> gnss, const InsConfig& cfg,
                       std::span<const Outage> outages, const InsRunOptions& options) {
  if (imu.size() < 2) return fail(Errc::invalid_argument, "IMU: fewer than 2 samples");
  if (gnss.empty()) return fail(Errc::invalid_argument, "GNSS: no epochs");
  InsRun run;
  run.t_first_imu_tag_s = imu.front().t_s;
  const GnssOrderReport order = sort_gnss_epochs(gnss);
  run.stats.gnss_out_of_order = order.out_of_order;
  run.stats.gnss_duplicates = order.duplicates;
  run.stats.gnss_epochs = static_cast<int>(gnss.size());
  fill_velocities(gnss);

  const Eigen::Vector3d e = cfg.mount_euler_deg * k_deg;
  const Eigen::Matrix3d c_mount = euler_to_ctm(e.x(), e.y(), e.z());
  const Eigen::Vector3d lever_b = cfg.antenna_lever_m - cfg.imu_lever_m;
  const double offset = cfg.imu_time_offset_s;
  const double t0 = imu.front().t_s + offset;

  // Median step for the irregular-step count.
  std::vector<double> steps;
  steps.reserve(std::min<std::size_t>(imu.size(), 2001));
  for (std::size_t i = 1; i < imu.size() && i <= 2000; ++i) steps.push_back(imu[i].t_s - imu[i - 1].t_s);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double dt_nominal = steps[steps.size() / 2];

  // Static window: from the first IMU sample to 1 s before the GNSS speed first exceeds the
  // static threshold.
  double static_end = gnss.back().t_s;
  for (const GnssEpoch& g : gnss)
    if (g.t_s >= t0 && horizontal_speed(g) > cfg.static_speed_m_s) {
      static_end = g.t_s - 1.0;
      break;
    }
  run.stats.static_end_t_s = static_end;
  if (static_end - t0 < cfg.min_static_s)
    return fail(Errc::invalid_argument,
                fmt::format("alignment: only {:.1f} s of static data at the start (need {:.1f} s with GNSS speed < "
                            "{} m/s)",
                            std::max(0.0, static_end - t0), cfg.min_static_s, cfg.static_speed_m_s));
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), w_sum = Eigen::Vector3d::Zero();
  int n_static = 0;
  for (const ImuRecord& r : imu) {
    if (r.t_s + offset > static_end) break;
    f_sum += c_mount * r.accel_m_s2;
    w_sum += c_mount * r.gyro_rad_s;
    ++n_static;
  }
  const Eigen::Vector3d f_mean = f_sum / n_static;
  const double roll = std::atan2(-f_mean.y(), -f_mean.z());
  const double pitch = std::atan2(f_mean.x(), std::hypot(f_mean.y(), f_mean.z()));

  // Initial state at the first fix (the vehicle is static, so its time does not matter).
  const GnssEpoch& g0 = gnss.front();
  NavState nav;
  nav.t_s = t0;
  nav.q_bn = Eigen::Quaterniond(dcm_bn_from_euler(roll, pitch, 0.0));
  const Geodetic p0 = geodetic_offset(Geodetic{g0.lat_rad, g0.lon_rad, g0.h_m}, -(nav.q_bn * lever_b));
  nav.lat_rad = p0.lat_rad;
  nav.lon_rad = p0.lon_rad;
  nav.h_m = p0.h_m;
  ImuErrors errors;
  // The vertical Earth-rate component is known without the heading; the horizontal one
  // (5.6e-5 rad/s here) stays inside the initial bias sigma.
  const Eigen::Vector3d w_ie_vertical(0.0, 0.0, earth_rate_ned(nav.lat_rad).z());
  errors.gyro_bias_rad_s = w_sum / n_static - nav.q_bn.conjugate() * w_ie_vertical;

  if (cfg.scale_factors)
    return run_filter<k_ins_states_scale>(std::move(run), imu, gnss, cfg, outages, options, nav, errors, g0, c_mount,
                                          lever_b, t0, offset, dt_nominal);
  return run_filter<k_ins_states>(std::move(run), imu, gnss, cfg, outages, options, nav, errors, g0, c_mount, lever_b,
                                  t0, offset, dt_nominal);
}

}  // namespace ramanbench::calibration::ins
