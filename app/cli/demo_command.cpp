// `ramanbench demo [--out DIR]`: the main job on simulated instruments, end to end. It runs
// the software-in-the-loop calibration on the bundled vehicle trajectory (AI shots simulated
// along drive 0708, the cascaded EKF estimating k_eff, the bias and the rest), derives
// lambda_opt, starts the RBL-1 laser simulator as a real Modbus/TCP server on loopback, runs the
// Rb-film excitation sweep (325, 735 and 1100 nm and lambda_opt) through the batch runner,
// processes and writes every spectrum, builds the sweep report and prints where it all is.
#include <chrono>
#include <filesystem>
#include <fmt/core.h>
#include <memory>
#include <string>

#include "cli/calibration_plots.hpp"
#include "cli/commands.hpp"
#include "cli/demo_plan.hpp"
#include "cli/paths.hpp"
#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/report.hpp"
#include "ramanbench/calibration/result_file.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/calibration/trajectory.hpp"
#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/core/signal_guard.hpp"
#include "ramanbench/core/sweep/sweep_report.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::cli {
namespace {

namespace fs = std::filesystem;
namespace cal = calibration;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct CalibrationStep {
  cal::CalibrationReport report;
  fs::path result_json;
  std::vector<fs::path> plots;
};

// Stage 1: SIL shots along the bundled trajectory, the cascade, R.json and its plots.
Result<CalibrationStep> run_calibration(const fs::path& out) {
  const fs::path scenario_path = assets_dir() / "scenarios" / "butterfly_drive0708.toml";
  const fs::path trajectory_path = assets_dir() / "trajectories" / "drive0708_0-300s.csv";
  auto sc = cal::read_scenario(scenario_path);
  if (!sc) return tl::unexpected(sc.error());
  auto traj = cal::read_trajectory_csv(trajectory_path);
  if (!traj) return tl::unexpected(traj.error());
  auto shots = cal::simulate_measurements(*traj, *sc);
  if (!shots) return tl::unexpected(shots.error());
  const fs::path dir = out / "calibration";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(Errc::io_error, fmt::format("{}: cannot create folder: {}", dir.string(), ec.message()));
  if (auto w = write_file_atomic(dir / "shots.csv", cal::format_measurements_csv(*shots)); !w)
    return tl::unexpected(w.error());
  const cal::CascadeResult result = cal::run_cascade(*shots, *sc);
  CalibrationStep step{cal::make_report(result, *shots, *sc), dir / "R.json", {}};
  if (auto w = cal::write_result(step.result_json, step.report); !w) return tl::unexpected(w.error());
  auto plots = write_calibration_plots(dir, result, step.report, *sc);
  if (!plots) return tl::unexpected(plots.error());
  step.plots = *plots;
  if (step.report.status == cal::CascadeStatus::diverged || step.report.status == cal::CascadeStatus::fringe_ambiguity)
    return fail(Errc::numerical,
                fmt::format("calibration {}: {}", cal::to_string(step.report.status), step.report.reason));
  return step;
}

// The laser simulator a bench would have on the network: the RBL-1 register map served by
// libmodbus on loopback, here widely tunable so one source covers the paper's 325-1100 nm.
Result<std::string> start_laser(instruments::ModbusSimServer& server) {
  auto where = server.listen_tcp("127.0.0.1", 0);
  if (!where) return tl::unexpected(where.error());
  server.start();
  return fmt::format("modbus-tcp://{}?unit=1&profile=ramanbench-laser", *where);
}

void print_progress(const core::batch::Progress& p) {
  fmt::print("  [{:>3}/{:<3}] {:<52} {:6.1f} spectra/s\n", p.done, p.total, p.step, p.rate_per_s);
  std::fflush(stdout);
}

int run_demo(const std::string& out_arg) {
  const auto t0 = Clock::now();
  std::error_code ec;
  // Everything below works on the absolute folder, so nothing depends on the working directory
  // (docs/files.md: paths inside written files are relative to the file that holds them).
  const fs::path out = fs::absolute(out_arg, ec).lexically_normal();
  if (ec) return report_error("demo", fmt::format("{}: {}", out_arg, ec.message()));
  fs::create_directories(out, ec);
  if (ec) return report_error("demo", fmt::format("{}: cannot create folder: {}", out.string(), ec.message()));
  core::SignalGuard guard;  // SIGINT/SIGTERM: the runner stops and switches the laser off

  fmt::print("RamanBench {} demo -> {}\n\n", k_version, out.string());
  fmt::print("1. Calibration (software in the loop): butterfly AI gyro on drive 0708, 300 s, cascaded EKF\n");
  auto calib = run_calibration(out);
  if (!calib) return report_error("demo", calib.error().message);
  const auto& rep = calib->report;
  fmt::print("   k_eff = {:.10g} +- {:.2g} 1/m, bias = {:.3g} +- {:.2g} rad/s, mean NIS {:.2f}\n",
             rep.k_eff_per_m.value, rep.k_eff_per_m.sigma, rep.bias_rad_s.value, rep.bias_rad_s.sigma, rep.mean_nis);
  fmt::print("   lambda_opt = {:.5f} +- {:.2g} nm ({})  [{:.1f} s]\n\n", rep.lambda_opt_nm.value,
             rep.lambda_opt_nm.sigma,
             rep.plausibility.plausible ? "plausible" : "IMPLAUSIBLE: " + rep.plausibility.reason, seconds_since(t0));

  fmt::print("2. Instruments: RBL-1 laser simulator (Modbus/TCP, libmodbus) and simulated spectrometers\n");
  instruments::ModbusSimServer laser_server(demo_laser_config());
  auto laser_uri = start_laser(laser_server);
  if (!laser_uri) return report_error("demo", laser_uri.error().message);
  fmt::print("   laser {}\n", *laser_uri);
  const fs::path plan_path = out / "demo_plan.toml";
  if (auto w = write_file_atomic(plan_path, demo_plan_text(*laser_uri, calib->result_json.lexically_relative(out))); !w)
    return report_error("demo", w.error().message);
  auto plan = core::batch::load_plan(plan_path);
  if (!plan) return report_error("demo", plan.error().message);
  for (const auto& s : plan->instruments.spectrometers)
    fmt::print("   spectrometer {} for {:g}-{:g} nm excitation\n", s.uri, s.min_excitation_nm, s.max_excitation_nm);

  fmt::print("\n3. Batch: plan {} ({} spectra)\n", plan_path.string(), core::batch::plan_steps(*plan).size());
  core::batch::RunOptions ro;
  ro.out_dir = out / "batch";
  ro.software_version = k_software;
  ro.profile_dir = assets_dir() / "devices";
  ro.on_progress = print_progress;
  ro.on_log = [](const std::string& line) { fmt::print("   {}\n", line); };
  auto run = core::batch::run_plan(*plan, ro);
  laser_server.stop();
  if (!run) return report_error("demo", run.error().message);
  fmt::print("   laser: {}\n", run->laser_shutdown);
  if (run->outcome != core::batch::RunOutcome::completed)
    return report_error(
        "demo", fmt::format("batch {}: {}", run->outcome == core::batch::RunOutcome::stopped ? "stopped" : "failed",
                            run->reason));

  fmt::print("\n4. Excitation sweep report\n");
  std::vector<core::sweep::SweepSpectrum> spectra;
  const auto steps = core::batch::plan_steps(*plan);
  for (const auto& row : run->spectra) {
    auto s = core::sweep::load_sweep_spectrum(ro.out_dir / row.file, row.sample, row.repeat, row.power_at_sample_mw);
    if (!s) return report_error("demo", s.error().message);
    if (row.step < steps.size())
      s->simulated_sample = core::sweep::simulated_sample_of(core::batch::spectrometer_for(*plan, steps[row.step]));
    spectra.push_back(std::move(*s));
  }
  core::sweep::SweepOptions so;
  so.lambda_opt_nm = rep.lambda_opt_nm.value;
  so.lambda_opt_sigma_nm = rep.lambda_opt_nm.sigma;
  // The wavelength the runner used for "calibrated" (it snaps lambda_opt to the laser's range on
  // its own copy of the plan), read from the spectra it took.
  for (const auto& row : run->spectra)
    if (row.step < steps.size() &&
        plan->samples[steps[row.step].sample].excitations[steps[row.step].excitation].calibrated)
      so.lambda_opt_used_nm = row.excitation_nm;
  auto sweep = core::sweep::analyse_sweep(spectra, so);
  if (!sweep) return report_error("demo", sweep.error().message);
  auto files = core::sweep::write_sweep_report(ro.out_dir, *sweep, spectra);
  if (!files) return report_error("demo", files.error().message);
  for (const auto& r : *sweep) fmt::print("{}", core::sweep::format_sweep_table(r));

  fmt::print("\nWritten:\n");
  fmt::print("  {:<40} R.json, shots.csv, estimates/sensitivity/innovations PNGs\n", (out / "calibration").string());
  fmt::print("  {:<40} {} spectra (csv, jdx, json, peaks.csv, png), summary.csv, journal\n", ro.out_dir.string(),
             run->spectra.size());
  for (const auto& f : *files) fmt::print("  {}\n", f.string());
  fmt::print("\ndemo finished in {:.1f} s\n", seconds_since(t0));
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& root, CommandRun& run) {
  auto out = std::make_shared<std::string>("out/demo");
  CLI::App* cmd = root.add_subcommand("demo",
                                      "Run the main job on simulated instruments: SIL calibration -> "
                                      "lambda_opt -> Rb-film excitation sweep -> report");
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  cmd->callback([out, &run] { run = [out] { return run_demo(*out); }; });
}

}  // namespace ramanbench::cli
