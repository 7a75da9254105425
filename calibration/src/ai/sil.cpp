// The SIL generator: shot timing, trajectory averages over each sequence, the commanded
// laser phase, and the noisy read-out from the true parameters.
#include "ramanbench/calibration/sil.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

namespace ramanbench::calibration {

NormalSource::NormalSource(std::uint64_t seed) : engine_(seed) {}

double NormalSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 53-bit uniforms in (0, 1].
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(k_two_pi * u2);
  has_spare_ = true;
  return r * std::cos(k_two_pi * u2);
}

namespace {
// Linear interpolation of a body vector at t (t inside the trajectory).
Eigen::Vector3d interp(const std::vector<double>& ts, const std::vector<Eigen::Vector3d>& v, double t) {
  auto it = std::upper_bound(ts.begin(), ts.end(), t);
  if (it == ts.begin()) return v.front();
  if (it == ts.end()) return v.back();
  const auto i = static_cast<std::size_t>(it - ts.begin());
  const double a = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  return (1.0 - a) * v[i - 1] + a * v[i];
}
}  // namespace

ShotInput shot_input_at(const Trajectory& traj, const SensorConfig& sensor, double t0) {
  const PulseSequence seq = make_sequence(sensor.geometry);
  const double t_end = t0 + seq.duration_s(sensor.T_s);
  // Grid: the sequence ends, the pulses and every sample in between; the specific force is
  // piecewise linear on it, so the atom displacement integrates exactly.
  std::vector<double> grid;
  for (std::size_t i = 0; i < seq.count; ++i) grid.push_back(t0 + seq.time_over_T[i] * sensor.T_s);
  for (auto it = std::upper_bound(traj.t_s.begin(), traj.t_s.end(), t0); it != traj.t_s.end() && *it < t_end; ++it)
    grid.push_back(*it);
  std::sort(grid.begin(), grid.end());
  ShotInput in;
  in.t_s = t0;
  double omega_int = 0, fl_int = 0, fk_int = 0;
  double X = 0, V = 0;  // atom displacement and velocity along k_eff relative to the sensor
  double weighted = 0;
  std::size_t pulse = 0;
  auto add_pulse = [&](double t) {
    while (pulse < seq.count && std::abs(t - (t0 + seq.time_over_T[pulse] * sensor.T_s)) < 1e-12) {
      weighted += seq.weight[pulse] * X;
      ++pulse;
    }
  };
  add_pulse(grid.front());
  for (std::size_t j = 1; j < grid.size(); ++j) {
    const double ta = grid[j - 1], tb = grid[j], h = tb - ta;
    if (h <= 0) {
      add_pulse(tb);
      continue;
    }
    const Eigen::Vector3d wa = interp(traj.t_s, traj.omega_rad_s, ta), wb = interp(traj.t_s, traj.omega_rad_s, tb);
    const Eigen::Vector3d fa = interp(traj.t_s, traj.f_mps2, ta), fb = interp(traj.t_s, traj.f_mps2, tb);
    omega_int += 0.5 * h * sensor.axis.dot(wa + wb);
    fl_int += 0.5 * h * sensor.launch_axis.dot(fa + fb);
    fk_int += 0.5 * h * sensor.k_axis.dot(fa + fb);
    // Free-falling atoms accelerate at -f relative to the sensor.
    const double ua = -sensor.k_axis.dot(fa), ub = -sensor.k_axis.dot(fb);
    X += V * h + (2.0 * ua + ub) * h * h / 6.0;
    V += 0.5 * (ua + ub) * h;
    add_pulse(tb);
  }
  const double dur = t_end - t0;
  in.omega_ref_rad_s = omega_int / dur;
  in.f_launch_mps2 = fl_int / dur;
  in.f_k_mps2 = fk_int / dur;
  in.kinematic_m = weighted;
  return in;
}

double commanded_phase(const SensorModel& model, const ModelParams<double>& nominal, ShotInput in, std::size_t shot) {
  in.commanded_phase_rad = 0;
  const auto& steps = model.config().phase_steps_rad;
  const double phi = 0.5 * k_pi - model.phase_rad(nominal, in) + steps[shot % steps.size()];
  double wrapped = std::fmod(phi, k_two_pi);
  if (wrapped < 0) wrapped += k_two_pi;
  return wrapped;
}

Result<MeasurementSet> simulate_measurements(const Trajectory& traj, const Scenario& sc, const Trajectory* reference) {
  if (!sc.truth)
    return fail(Errc::invalid_argument, fmt::format("{}: [truth] is needed to simulate measurements", sc.name));
  if (traj.size() < 2) return fail(Errc::invalid_argument, "trajectory: fewer than 2 samples");
  const SensorModel model(sc.sensor);
  const double dur = model.sequence().duration_s(sc.sensor.T_s);
  MeasurementSet m;
  m.geometry = sc.sensor.geometry;
  m.T_s = sc.sensor.T_s;
  m.cycle_s = sc.sensor.cycle_s;
  NormalSource noise(sc.noise.seed);
  // With a reference, the shots span the time both cover.
  double t_first = traj.t_s.front(), t_last = traj.t_s.back();
  if (reference) {
    if (reference->size() < 2) return fail(Errc::invalid_argument, "reference: fewer than 2 samples");
    t_first = std::max(t_first, reference->t_s.front());
    t_last = std::min(t_last, reference->t_s.back());
    if (!(t_last > t_first))
      return fail(Errc::invalid_argument,
                  fmt::format("reference: covers {:.3f} ... {:.3f} s, which does not overlap the "
                              "trajectory's {:.3f} ... {:.3f} s",
                              reference->t_s.front(), reference->t_s.back(), traj.t_s.front(), traj.t_s.back()));
  }
  // Laser-phase jitter: first-order Gauss-Markov (tau 10 s) about the true offset, the
  // process EKF2 assumes for phi_L; it starts from its stationary distribution.
  const double phase_tau_s = 10.0;
  const double phase_phi = std::exp(-sc.sensor.cycle_s / phase_tau_s);
  double jitter = sc.noise.laser_phase_sigma_rad * noise.next();
  ModelParams<double> truth = *sc.truth;
  for (std::size_t k = 0;; ++k) {
    const double t0 = t_first + static_cast<double>(k) * sc.sensor.cycle_s;
    if (t0 + dur > t_last) break;
    Shot s;
    ShotInput world = shot_input_at(traj, sc.sensor, t0);
    s.input = reference ? shot_input_at(*reference, sc.sensor, t0) : world;
    s.input.commanded_phase_rad = commanded_phase(model, sc.nominal, s.input, k);
    world.commanded_phase_rad = s.input.commanded_phase_rad;
    if (k > 0)
      jitter =
          phase_phi * jitter + sc.noise.laser_phase_sigma_rad * std::sqrt(1 - phase_phi * phase_phi) * noise.next();
    truth.laser_phase_rad = sc.truth->laser_phase_rad + jitter;
    const double p = model.probability(truth, world);
    double var = sc.noise.probability_sigma * sc.noise.probability_sigma;
    if (sc.noise.atom_number > 0) var += std::clamp(p * (1 - p), 0.0, 0.25) / sc.noise.atom_number;
    s.probability = std::clamp(p + std::sqrt(var) * noise.next(), 0.0, 1.0);
    m.shots.push_back(s);
  }
  if (m.shots.empty())
    return fail(Errc::invalid_argument,
                fmt::format("trajectory: {} s is shorter than one sequence of {} s", t_last - t_first, dur));
  return m;
}

Trajectory with_gyro_errors(const Trajectory& traj, double arw, double walk, std::uint64_t seed) {
  Trajectory r = traj;
  NormalSource n(seed);
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double dt = i > 0 ? r.t_s[i] - r.t_s[i - 1] : (r.size() > 1 ? r.t_s[1] - r.t_s[0] : 1.0);
    for (int a = 0; a < 3; ++a) {
      if (i > 0) bias[a] += walk * std::sqrt(dt) * n.next();
      r.omega_rad_s[i][a] += bias[a] + arw / std::sqrt(dt) * n.next();
    }
  }
  return r;
}

}  // namespace ramanbench::calibration
