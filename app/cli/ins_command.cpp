// `ramanbench ins --imu IMU --gnss GNSS --out TRAJ.csv [--outage START:DURATION]...
// [--config FILE] [--plots DIR] [--sweep DURATION]...`: the INS/GNSS reference trajectory
// for `simulate-ai`, with simulated GNSS outages and their measured errors.
#include <filesystem>
#include <fmt/core.h>
#include <memory>

#include "cli/commands.hpp"
#include "cli/ins_plots.hpp"
#include "ramanbench/calibration/ins/ins_outage_eval.hpp"
#include "ramanbench/calibration/ins/ins_trajectory_csv.hpp"
#include "ramanbench/calibration/ins/raw_log_reader.hpp"
#include "ramanbench/calibration/trajectory.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::cli {
namespace {

namespace ins = calibration::ins;

struct InsArgs {
  std::string imu, gnss, out, config, plots, truth;
  double truth_step_s = 0.01;
  std::vector<std::string> outages;
  std::vector<double> sweeps;
  double sweep_start_s = 60, sweep_spacing_s = 10;
};

void print_stats(const ins::InsRun& run) {
  const auto& s = run.stats;
  const double t0 = run.t_first_imu_tag_s;
  fmt::print("IMU   {} samples, {} repeated/backward time tags skipped, {} irregular steps\n", s.imu_samples,
             s.imu_repeats_skipped, s.imu_irregular_steps);
  fmt::print(
      "GNSS  {} epochs: {} used ({} float), {} float dropped, {} withheld, {} waiting for heading, "
      "{} gated, {} outside the IMU span, {} out of order (sorted), {} duplicates (dropped)\n",
      s.gnss_epochs, s.gnss_used, s.gnss_float_used, s.gnss_float_dropped, s.gnss_withheld, s.gnss_waiting_for_heading,
      s.gnss_rejected, s.gnss_outside_imu, s.gnss_out_of_order, s.gnss_duplicates);
  fmt::print(
      "align static until {:.1f} s, heading from GNSS course at {:.1f} s (yaw shift {:.1f} deg); "
      "mean position NIS {:.2f} (3 expected)\n",
      s.static_end_t_s - t0, s.heading_t_s - t0, s.heading_correction_rad / ins::k_deg, s.nis_pos_mean);
}

// With a truth record there is nothing to estimate: the trajectory is what a perfect IMU
// would have measured along it (docs/calibration.md, "A trajectory from a truth attitude"), for simulate-ai.
int run_truth_command(const InsArgs& a) {
  namespace cal = calibration;
  auto nav = cal::read_truth_nav(a.truth);
  if (!nav) return report_error("ins", nav.error().message);
  auto traj = cal::trajectory_from_truth_nav(*nav, a.truth_step_s);
  if (!traj) return report_error("ins", traj.error().message);
  if (auto w = write_file_atomic(a.out, cal::format_trajectory_csv(*traj)); !w)
    return report_error("ins", w.error().message);
  fmt::print("{}: {} truth records -> {} rows every {} s over {:.1f} s (rates from the truth attitude) -> {}\n",
             a.truth, nav->size(), traj->size(), a.truth_step_s, traj->t_s.back() - traj->t_s.front(), a.out);
  return 0;
}

int run_ins_command(const InsArgs& a) {
  if (!a.truth.empty()) return run_truth_command(a);
  ins::InsConfig cfg;
  if (!a.config.empty()) {
    auto text = read_file(a.config);
    if (!text) return report_error("ins", text.error().message);
    auto c = ins::parse_ins_config(*text, a.config);
    if (!c) return report_error("ins", c.error().message);
    cfg = *c;
  }
  std::vector<ins::Outage> outages;
  for (const auto& o : a.outages) {
    auto p = ins::parse_outage(o);
    if (!p) return report_error("ins", p.error().message);
    outages.push_back(*p);
  }
  // A gzip file (by its magic bytes) is a raw log: the IMU csv with its .tag.gz beside it, or a
  // gzipped .pos; anything else is the converted text.
  auto imu = [&]() -> Result<std::vector<ins::ImuRecord>> {
    if (!ins::is_gzip_file(a.imu)) return ins::read_imu_text(a.imu);
    auto raw = ins::read_raw_imu(a.imu);
    if (!raw) return tl::unexpected(raw.error());
    fmt::print("{}: raw log, {} samples, GPS week {}, tick stretch {:+.1f} ppm (from {})\n", a.imu, raw->records.size(),
               raw->gps_week, (raw->stretch - 1.0) * 1e6, ins::time_tag_path_for(a.imu).string());
    return std::move(raw->records);
  }();
  if (!imu) return report_error("ins", imu.error().message);
  auto gnss = ins::is_gzip_file(a.gnss) ? ins::read_rtklib_pos_gz(a.gnss) : ins::read_rtklib_pos(a.gnss);
  if (!gnss) return report_error("ins", gnss.error().message);

  auto run = ins::run_ins(*imu, *gnss, cfg, outages);
  if (!run) return report_error("ins", run.error().message);
  if (auto w = write_file_atomic(a.out, ins::format_trajectory_csv(run->rows)); !w)
    return report_error("ins", w.error().message);
  fmt::print("{}: {} rows -> {}\n", a.imu, run->rows.size(), a.out);
  print_stats(*run);
  if (run->states > ins::k_ins_states) {
    const ins::ImuErrors& e = run->final_errors;
    const ins::ImuErrors& sd = run->final_errors_sigma;
    fmt::print(
        "21 states: gyro scale [{:+.2e}, {:+.2e}, {:+.2e}] +- [{:.1e}, {:.1e}, {:.1e}], accelerometer scale "
        "[{:+.2e}, {:+.2e}, {:+.2e}] +- [{:.1e}, {:.1e}, {:.1e}]; b_a [{:+.3f}, {:+.3f}, {:+.3f}] m/s^2\n",
        e.gyro_scale.x(), e.gyro_scale.y(), e.gyro_scale.z(), sd.gyro_scale.x(), sd.gyro_scale.y(), sd.gyro_scale.z(),
        e.accel_scale.x(), e.accel_scale.y(), e.accel_scale.z(), sd.accel_scale.x(), sd.accel_scale.y(),
        sd.accel_scale.z(), e.accel_bias_m_s2.x(), e.accel_bias_m_s2.y(), e.accel_bias_m_s2.z());
  }

  for (const ins::OutageResult& r : ins::outage_results(*run, outages)) {
    if (!r.valid) {
      fmt::print("outage {:.1f}:{:.1f} s: no fixed withheld epoch after the heading was set\n", r.outage.start_s,
                 r.outage.duration_s);
      continue;
    }
    fmt::print(
        "outage {:.1f}:{:.1f} s: at its end horizontal {:.2f} m (1-sigma {:.2f}), vertical {:.2f} m, "
        "velocity {:.3f} m/s\n",
        r.outage.start_s, r.outage.duration_s, r.horizontal_err_m, r.horizontal_sigma_m, r.vertical_err_m,
        r.speed_err_m_s);
  }

  std::vector<ins::OutageSweep> sweeps;
  const double span_s = imu->back().t_s - imu->front().t_s;
  for (double d : a.sweeps) {
    auto sw = ins::sweep_outages(*imu, *gnss, cfg, d, a.sweep_start_s, a.sweep_spacing_s, span_s);
    if (!sw) return report_error("ins", sw.error().message);
    fmt::print(
        "sweep {:.0f} s outages x {} (every {:.0f} s from {:.0f} s): horizontal at end median {:.2f} m, "
        "p95 {:.2f} m, max {:.2f} m; 3-D median {:.2f} m; velocity median {:.3f} m/s, p95 {:.3f} m/s; "
        "error/sigma median {:.2f} (0.83 if consistent)\n",
        d, sw->horizontal_m.n, a.sweep_spacing_s, a.sweep_start_s, sw->horizontal_m.median, sw->horizontal_m.p95,
        sw->horizontal_m.max, sw->err_3d_m.median, sw->speed_m_s.median, sw->speed_m_s.p95,
        sw->normalized_horizontal.median);
    sweeps.push_back(std::move(*sw));
  }

  if (!a.plots.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.plots, ec);
    if (ec) return report_error("ins", fmt::format("{}: cannot create folder: {}", a.plots, ec.message()));
    const auto route = std::filesystem::path(a.plots) / "ins_route.png";
    const auto errors = std::filesystem::path(a.plots) / "ins_errors.png";
    if (auto w = write_ins_route_png(route, *run, *gnss); !w) return report_error("ins", w.error().message);
    if (auto w = write_ins_errors_png(errors, *run, sweeps); !w) return report_error("ins", w.error().message);
    fmt::print("plots -> {}, {}\n", route.string(), errors.string());
  }
  return 0;
}

}  // namespace

void add_ins_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<InsArgs>();
  CLI::App* cmd = root.add_subcommand("ins",
                                      "INS/GNSS reference trajectory (15-state EKF) from an IMU text file and "
                                      "an RTKLIB .pos file, with simulated GNSS outages");
  auto* imu = cmd->add_option("--imu", args->imu,
                              "IMU text file: gps_sow wx wy wz [rad/s] fx fy fz [m/s^2] (IMU axes), or the raw "
                              "IMU.csv.gz (g, deg/s, tick) with IMU.csv.tag.gz beside it")
                  ->check(CLI::ExistingFile);
  auto* gnss =
      cmd->add_option("--gnss", args->gnss, "RTKLIB .pos solution file (or .pos.gz)")->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Trajectory CSV for simulate-ai (written atomically)")->required();
  cmd->add_option("--outage", args->outages, "Withhold GNSS for START:DURATION s (START after the first IMU sample)");
  cmd->add_option("--config", args->config, "Settings file (key = value; see calibration/INS.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--plots", args->plots, "Folder for ins_route.png and ins_errors.png");
  cmd->add_option("--sweep", args->sweeps, "Measure DURATION-s outages spread over the drive (independent runs)")
      ->check(k_positive);
  cmd->add_option("--sweep-start", args->sweep_start_s, "First sweep outage start, s (default 60)")
      ->check(k_non_negative);
  cmd->add_option("--sweep-spacing", args->sweep_spacing_s, "Spacing of sweep outage starts, s (default 10)")
      ->check(k_positive);
  cmd->add_option("--truth", args->truth,
                  "Instead of --imu/--gnss: a KF-GINS truth.nav, written as the trajectory a perfect IMU would give")
      ->check(CLI::ExistingFile)
      ->excludes(imu)
      ->excludes(gnss);
  cmd->add_option("--truth-step", args->truth_step_s, "Sample step of the --truth trajectory, s (default 0.01)")
      ->check(k_positive);
  cmd->callback([args, &run] {
    // --imu and --gnss are required unless --truth replaces them (a usage error, exit code 2).
    if (args->truth.empty() && args->imu.empty()) throw CLI::RequiredError("--imu");
    if (args->truth.empty() && args->gnss.empty()) throw CLI::RequiredError("--gnss");
    run = [args] { return run_ins_command(*args); };
  });
}

}  // namespace ramanbench::cli
