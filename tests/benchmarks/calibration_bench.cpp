// Calibration-engine benchmarks (docs/calibration.md, "Speed"): one EKF1 and one EKF2 predict +
// scalar update, one h2 evaluation, the central-difference EKF2 baseline re-measured here,
// and the whole cascade over the 300 s drive_0708 trajectory (30 000 IMU steps, 600 shots).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/orientation_shots.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/test_support.hpp"

namespace {
using namespace ramanbench::calibration;

const std::filesystem::path k_assets = ramanbench::test::source_assets_dir();

const Scenario& butterfly() {
  static const Scenario s = *read_scenario(k_assets / "scenarios/butterfly_drive0708.toml");
  return s;
}

ShotInput typical_shot() { return {100.0, 1.3, 0.05, 9.8, 0.2, 1e-7}; }

void BM_Ekf1Step(benchmark::State& state) {
  const Scenario& sc = butterfly();
  const SensorModel model(sc.sensor);
  auto [x1, x2] = normalised_states(sc.nominal);
  auto [s1, s2] = normalised_sigmas(sc.nominal_sigma);
  Ekf<3> ekf(x1, Mat1(s1.cwiseAbs2().asDiagonal()));
  const ModelParams<double> theta = assemble_params(x1, x2);
  const FringeShape<double> shape = model.shape(theta);  // EKF2's parameters are fixed for EKF1
  const Propagation1 prop = ekf1_propagation(sc.filter, sc.filter.imu_step_s, sc.sensor.cycle_s);
  const ShotInput in = typical_shot();
  double z = 0.5;
  for (auto _ : state) {
    ekf.predict_diagonal(prop.phi, prop.qd);
    const Evaluation1 e = evaluate_ekf1(model, ekf.x(), theta, shape, in);
    const auto u = ekf.update_scalar(z - e.probability, e.H, 1.25e-6, 1e9);
    benchmark::DoNotOptimize(u);
    z = 0.5 + 1e-4 * (z - 0.5);  // keep the state moving a little, inside the gate
    if (!ekf.healthy()) ekf = Ekf<3>(x1, Mat1(s1.cwiseAbs2().asDiagonal()));
  }
}
BENCHMARK(BM_Ekf1Step);

template <bool kCentralDifference>
void ekf2_step(benchmark::State& state) {
  const Scenario& sc = butterfly();
  const SensorModel model(sc.sensor);
  auto [x1, x2] = normalised_states(sc.nominal);
  auto [s1, s2] = normalised_sigmas(sc.nominal_sigma);
  Ekf<9> ekf(x2, Mat2(s2.cwiseAbs2().asDiagonal()));
  const Propagation2 prop = ekf2_propagation(sc.filter, sc.sensor.cycle_s, sc.sensor.cycle_s, 3e-3);
  const ShotInput in = typical_shot();
  for (auto _ : state) {
    ekf.predict_diagonal(prop.phi, prop.qd);
    double h = 0;
    Vec2 H;
    if constexpr (kCentralDifference) {
      h = model.probability(assemble_params(x1, ekf.x()), in);
      for (int i = 0; i < 9; ++i) {
        Vec2 a = ekf.x(), b = ekf.x();
        const double step = 1e-6 * std::max(1.0, std::abs(a[i]));
        a[i] += step;
        b[i] -= step;
        H[i] = (model.probability(assemble_params(x1, a), in) - model.probability(assemble_params(x1, b), in)) /
               (2 * step);
      }
    } else {
      const Evaluation2 e = evaluate_ekf2(model, x1, ekf.x(), in);
      h = e.probability;
      H = e.H;
    }
    const auto u = ekf.update_scalar(h + 1e-4 - h, H, 1.25e-6, 1e9);
    benchmark::DoNotOptimize(u);
  }
}
void BM_Ekf2Step(benchmark::State& state) { ekf2_step<false>(state); }
void BM_Ekf2StepCentralDifference(benchmark::State& state) { ekf2_step<true>(state); }
BENCHMARK(BM_Ekf2Step);
BENCHMARK(BM_Ekf2StepCentralDifference);

void BM_H2Evaluation(benchmark::State& state) {
  const Scenario& sc = butterfly();
  const SensorModel model(sc.sensor);
  const ShotInput in = typical_shot();
  ModelParams<double> p = sc.nominal;
  for (auto _ : state) {
    p.laser_phase_rad += 1e-12;
    benchmark::DoNotOptimize(model.probability(p, in));
  }
}
BENCHMARK(BM_H2Evaluation);

void BM_CascadeDrive300s(benchmark::State& state) {
  const Scenario& sc = butterfly();
  static const MeasurementSet m = [&] {
    const auto traj = read_trajectory_csv(k_assets / "trajectories/drive0708_0-300s.csv");
    return *simulate_measurements(*traj, sc);
  }();
  for (auto _ : state) {
    const CascadeResult r = run_cascade(m, sc);
    benchmark::DoNotOptimize(r.x2);
  }
  state.counters["shots"] = static_cast<double>(m.shots.size());
}
BENCHMARK(BM_CascadeDrive300s)->Unit(benchmark::kMillisecond);

// The paper's orientation evaluation from shots: 100 Monte Carlo seeds of 600 shots each on
// the 300 s drive, every shot's rate recovered twice (calibrated and nominal parameters).
void BM_Orientation100Runs(benchmark::State& state) {
  const Scenario& sc = butterfly();
  static const Trajectory traj = *read_trajectory_csv(k_assets / "trajectories/drive0708_0-300s.csv");
  const ModelParams<double> calibrated = *sc.truth;
  for (auto _ : state) {
    auto mc = shot_orientation_monte_carlo(traj, sc, calibrated, 100);
    benchmark::DoNotOptimize(mc);
  }
  state.counters["shots"] = 100.0 * 600;
}
BENCHMARK(BM_Orientation100Runs)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
