// `ramanbench simulate-ai --trajectory T.csv --scenario S.toml --out M.csv [--reference REF.csv]`:
// the SIL generator — AI shots from a trajectory and a scenario's true parameters. With
// --reference the atoms move with T (the truth) while the shots carry REF's rates and forces
// (an INS solution or the raw gyro), as a real sensor's would.
#include <fmt/core.h>

#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::cli {
namespace {

struct SimulateArgs {
  std::string trajectory, scenario, out, reference, reference_noise;
  std::optional<std::uint64_t> seed;
};

int run_simulate(const SimulateArgs& a) {
  namespace cal = calibration;
  auto sc = cal::read_scenario(a.scenario);
  if (!sc) return report_error("simulate-ai", sc.error().message);
  if (!sc->truth) return report_error("simulate-ai", fmt::format("{}: needs a [truth] table to simulate", a.scenario));
  if (a.seed) sc->noise.seed = *a.seed;
  auto traj = cal::read_trajectory_csv(a.trajectory);
  if (!traj) return report_error("simulate-ai", traj.error().message);
  std::optional<cal::Trajectory> ref;
  if (!a.reference.empty()) {
    auto r = cal::read_trajectory_csv(a.reference);
    if (!r) return report_error("simulate-ai", r.error().message);
    ref = std::move(*r);
  }
  if (!a.reference_noise.empty()) {
    // ARW:WALK, a gyro's errors added to the reference (or to the trajectory as its reference).
    auto g = parse_gyro_errors(a.reference_noise, "--reference-noise");
    if (!g) return report_error("simulate-ai", g.error().message);
    ref = cal::with_gyro_errors(ref ? *ref : *traj, g->arw_rad_per_sqrt_s, g->bias_walk_rad_s_per_sqrt_s,
                                sc->noise.seed + 1);
  }
  auto m = cal::simulate_measurements(*traj, *sc, ref ? &*ref : nullptr);
  if (!m) return report_error("simulate-ai", fmt::format("{}{}", ref ? a.reference + ": " : "", m.error().message));
  if (auto w = write_file_atomic(a.out, cal::format_measurements_csv(*m)); !w)
    return report_error("simulate-ai", w.error().message);
  fmt::print("{}: {} shots ({}, T = {} s, one every {} s, seed {}) from {}{} -> {}\n", a.scenario, m->shots.size(),
             cal::to_string(sc->sensor.geometry), sc->sensor.T_s, sc->sensor.cycle_s, sc->noise.seed, a.trajectory,
             ref ? fmt::format(" (reference {}{})", a.reference.empty() ? "itself" : a.reference,
                               a.reference_noise.empty() ? "" : " with gyro errors " + a.reference_noise)
                 : "",
             a.out);
  return 0;
}

}  // namespace

void add_simulate_ai_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = root.add_subcommand("simulate-ai",
                                      "Simulate atom-interferometer shots (SIL) along a trajectory "
                                      "from a scenario's true parameters");
  cmd->add_option("--trajectory", args->trajectory, "Trajectory CSV: t, omega_x..z (rad/s), f_x..z (m/s^2), body FRD")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", args->scenario, "Scenario TOML ([sensor], [truth], [nominal], [noise])")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Measurement CSV to write (atomically)")->required();
  cmd->add_option("--seed", args->seed, "Override the scenario's [noise] seed");
  cmd->add_option("--reference", args->reference,
                  "Reference trajectory the shots record (INS solution or raw gyro); the atoms still move with "
                  "--trajectory. Default: the trajectory itself (a perfect reference)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--reference-noise", args->reference_noise,
                  "ARW:WALK: add a gyro's errors to the reference (angle random walk rad/sqrt(s), bias walk "
                  "rad/s/sqrt(s)), seeded from the scenario's seed; model them in [filter] reference_*");
  cmd->callback([args, &run] { run = [args] { return run_simulate(*args); }; });
}

}  // namespace ramanbench::cli
