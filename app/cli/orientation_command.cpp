// `ramanbench orientation --trajectory TRAJ.csv|truth.nav --scenario S.toml --result R.json
// [--plots DIR] [--out FILE.csv]`: the paper's orientation-accuracy evaluation
// (docs/calibration.md, "Orientation accuracy"). The AI rate along the scenario's axis is modelled from the
// trajectory with the scenario's true scale error and bias (what simulate-ai used); it is
// integrated with the nominal parameters and with the ones `calibrate` wrote to R.json, and
// both angles are compared with the reference: the integrated reference rate (the
// simulator's truth) and, when the trajectory carries roll/pitch/yaw, the reference attitude.
// With --runs N it also simulates the shots themselves N times (projection, detection and
// laser-phase noise), recovers each shot's rate with both parameter sets and reports the
// improvement as mean +- sigma over the seeds (docs/calibration.md, "Orientation from shots").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/orientation_plots.hpp"
#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/calibration/ins/orientation_eval.hpp"
#include "ramanbench/calibration/orientation_shots.hpp"
#include "ramanbench/calibration/result_file.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/trajectory.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::cli {
namespace {

namespace cal = calibration;
namespace ins = calibration::ins;

constexpr double k_paper_improvement_pct = 35.0;  // the paper's orientation-accuracy gain

struct OrientationArgs {
  std::string trajectory, scenario, result, plots, out;
  int runs = 0;  // shot-noise Monte Carlo seeds; 0: none
  bool three_axis = false;
  // The strapdown gyro of the three-axis variant, ARW:WALK; default: the drive's MEMS gyro as the
  // INS filter models it (ARW 1e-3 rad/sqrt(s); bias 1e-4 rad/s Gauss-Markov over 3600 s, i.e.
  // a walk of 1e-4 sqrt(2 / 3600) = 2.4e-6 rad/s/sqrt(s)).
  std::string gyro = "1e-3:2.4e-6";
};

// The parameters `calibrate` estimated, with the priors it used (to tell whose result it is).
struct CalibratedAxis {
  ins::AiAxisParams params;
  // Every parameter's estimate, file units (k_parameter_names), for --runs; else why not.
  std::optional<std::array<double, 12>> all_values;
  std::string all_values_missing;
  double eps_sigma = 0, bias_sigma_rad_s = 0;
  std::string geometry;
  double prior_k_eff_per_m = 0, prior_bias_rad_s = 0;
  bool converged = false;
};

// The parts of R.json this command uses; errors name the file and the first missing key.
Result<CalibratedAxis> read_calibrated_axis(const std::string& path) {
  auto r = cal::read_result(path);
  if (!r) return tl::unexpected(r.error());
  if (!r->eps_k) return tl::unexpected(r->missing_key("eps_k"));
  if (!r->bias_rad_s) return tl::unexpected(r->missing_key("bias_rad_s"));
  auto pk = r->parameter_prior("k_eff_per_m");
  if (!pk) return tl::unexpected(pk.error());
  auto pb = r->parameter_prior("bias_rad_s");
  if (!pb) return tl::unexpected(pb.error());
  if (!r->geometry) return tl::unexpected(r->missing_key("geometry"));
  const double eps = r->eps_k->value;
  if (1.0 + eps <= 0) return fail(Errc::parse_error, fmt::format("{}: eps_k.value {} is not above -1", path, eps));
  CalibratedAxis a;
  a.params = {eps, r->bias_rad_s->value};
  a.eps_sigma = r->eps_k->sigma;
  a.bias_sigma_rad_s = r->bias_rad_s->sigma;
  a.prior_k_eff_per_m = *pk;
  a.prior_bias_rad_s = *pb;
  a.geometry = *r->geometry;
  a.converged = r->converged;
  std::array<double, 12> values{};
  for (std::size_t i = 0; i < cal::k_parameter_names.size(); ++i) {
    auto v = r->parameter_value(cal::k_parameter_names[i]);
    if (!v) {
      a.all_values_missing = v.error().message;
      return a;
    }
    values[i] = *v;
  }
  a.all_values = values;
  return a;
}

// The result must come from this scenario's sensor: the same geometry and the same priors
// (a result of another sensor or axis would otherwise be applied silently).
Result<void> check_result_matches(const CalibratedAxis& r, const cal::Scenario& sc, const std::string& result_path,
                                  const std::string& scenario_path) {
  const std::string g{cal::to_string(sc.sensor.geometry)};
  if (r.geometry != g)
    return fail(Errc::invalid_argument, fmt::format("{}: geometry '{}' but {} has '{}': the result is for another "
                                                    "sensor",
                                                    result_path, r.geometry, scenario_path, g));
  auto differs = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); };
  if (differs(r.prior_k_eff_per_m, sc.nominal.k_eff_per_m))
    return fail(Errc::invalid_argument,
                fmt::format("{}: prior k_eff_per_m {} but {} [nominal] has {}: the result is "
                            "for another sensor",
                            result_path, r.prior_k_eff_per_m, scenario_path, sc.nominal.k_eff_per_m));
  if (differs(r.prior_bias_rad_s, sc.nominal.bias_rad_s))
    return fail(Errc::invalid_argument,
                fmt::format("{}: prior bias_rad_s {} but {} [nominal] has {}: the result is "
                            "for another sensor",
                            result_path, r.prior_bias_rad_s, scenario_path, sc.nominal.bias_rad_s));
  return {};
}

// The reference: time, body rate and attitude, with omega_in per sample when it is known.
struct Reference {
  cal::Trajectory traj;
  std::vector<Eigen::Vector3d> omega_in_ned;  // empty: unknown (no lat/velocity columns)
  std::string source;
};

// lat (rad), h (m) and v_n/v_e/v_d (m/s) of a `ramanbench ins` trajectory CSV, if it has them.
std::optional<std::vector<Eigen::Vector3d>> omega_in_from_csv(const std::string& text, std::size_t rows) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && (line.empty() || line.front() == '#')) {}
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    std::string f;
    while (std::getline(h, f, ',')) header.push_back(f);
  }
  const char* names[] = {"lat", "h", "v_n", "v_e", "v_d"};
  std::array<std::size_t, 5> col{};
  for (std::size_t c = 0; c < 5; ++c) {
    const auto it = std::find(header.begin(), header.end(), names[c]);
    if (it == header.end()) return std::nullopt;
    col[c] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(rows);
  std::vector<double> v(header.size());
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    std::size_t i = 0, pos = 0;
    while (i < v.size() && pos <= line.size()) {
      const std::size_t end = std::min(line.find(',', pos), line.size());
      // Already validated by the trajectory reader; a field that is not a number gives no omega_in.
      if (std::from_chars(line.data() + pos, line.data() + end, v[i]).ec != std::errc{}) return std::nullopt;
      ++i;
      pos = end + 1;
    }
    const Eigen::Vector3d vel(v[col[2]], v[col[3]], v[col[4]]);
    out.push_back(cal::ins::earth_rate_ned(v[col[0]]) + cal::ins::transport_rate_ned(v[col[0]], v[col[1]], vel));
  }
  if (out.size() != rows) return std::nullopt;
  return out;
}

Result<Reference> read_reference(const std::string& path) {
  Reference r;
  if (std::filesystem::path(path).extension() == ".nav") {
    auto nav = cal::read_truth_nav(path);
    if (!nav) return tl::unexpected(nav.error());
    auto traj = cal::trajectory_from_truth_nav(*nav);
    if (!traj) return tl::unexpected(traj.error());
    r.traj = std::move(*traj);
    // The slow platform stays within metres, so one latitude serves; transport rate ~2e-7 rad/s.
    r.omega_in_ned.assign(r.traj.size(), cal::ins::earth_rate_ned(nav->front().lat_rad));
    r.source = "truth attitude (KF-GINS truth.nav)";
    return r;
  }
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  auto traj = cal::parse_trajectory_csv(*text, path);
  if (!traj) return tl::unexpected(traj.error());
  r.traj = std::move(*traj);
  if (auto w = omega_in_from_csv(*text, r.traj.size())) r.omega_in_ned = std::move(*w);
  r.source = "trajectory attitude (roll/pitch/yaw)";
  return r;
}

void print_comparison(std::string_view what, const ins::OrientationComparison& c) {
  fmt::print(
      "{}: RMS uncalibrated {:.4f} mrad (max {:.4f}), calibrated {:.4f} mrad (max {:.4f}): "
      "improvement {:.1f} % (paper: {:.0f} %)\n",
      what, 1e3 * c.rms_uncalibrated_rad, 1e3 * c.max_uncalibrated_rad, 1e3 * c.rms_calibrated_rad,
      1e3 * c.max_calibrated_rad, c.improvement_pct, k_paper_improvement_pct);
}

void print_budget(std::string_view what, const ins::ErrorBudget& b) {
  fmt::print(
      "  budget {}: scale term RMS {:.4f} mrad (end {:+.4f}), bias term RMS {:.4f} mrad (end {:+.4f}); "
      "closed-form RMS {:.4f} mrad\n",
      what, 1e3 * b.scale_rms_rad, 1e3 * b.scale_end_rad, 1e3 * b.bias_rms_rad, 1e3 * b.bias_end_rad,
      1e3 * b.total_rms_rad);
}

std::string series_csv(const ins::OrientationComparison& c, std::span<const double> rate_ref,
                       std::span<const double> rate_ai, const ins::OrientationComparison* att) {
  std::string s = "t,omega_ref,omega_ai,theta_ref,theta_uncalibrated,theta_calibrated";
  s += att ? ",theta_attitude\n" : "\n";
  for (std::size_t i = 0; i < c.t_s.size(); ++i) {
    s += fmt::format("{:.6f},{:.9g},{:.9g},{:.12g},{:.12g},{:.12g}", c.t_s[i], rate_ref[i], rate_ai[i],
                     c.reference_rad[i], c.uncalibrated_rad[i], c.calibrated_rad[i]);
    s += att ? fmt::format(",{:.12g}\n", att->reference_rad[i]) : "\n";
  }
  return s;
}

int run_orientation(const OrientationArgs& a) {
  constexpr std::string_view cmd = "orientation";
  // Options first: a bad --gyro is reported before any work.
  auto gyro = parse_gyro_errors(a.gyro, "--gyro");
  if (!gyro) return report_error(cmd, gyro.error().message);
  auto sc = cal::read_scenario(a.scenario);
  if (!sc) return report_error(cmd, sc.error().message);
  if (!sc->truth)
    return report_error(cmd, fmt::format("{}: needs a [truth] table (the true scale error and bias)", a.scenario));
  auto res = read_calibrated_axis(a.result);
  if (!res) return report_error(cmd, res.error().message);
  if (auto ok = check_result_matches(*res, *sc, a.result, a.scenario); !ok)
    return report_error(cmd, ok.error().message);
  auto ref = read_reference(a.trajectory);
  if (!ref) return report_error(cmd, ref.error().message);
  const cal::Trajectory& tr = ref->traj;
  if (tr.size() < 2) return report_error(cmd, fmt::format("{}: fewer than 2 samples", a.trajectory));

  const Eigen::Vector3d axis = sc->sensor.axis.normalized();
  // eps is relative to the Rb-87 D2 k_eff, as calibrate reports eps_k.
  const ins::AiAxisParams truth{sc->truth->k_eff_per_m / cal::k_nominal_k_eff_per_m - 1.0, sc->truth->bias_rad_s};
  const ins::AiAxisParams nominal{sc->nominal.k_eff_per_m / cal::k_nominal_k_eff_per_m - 1.0, sc->nominal.bias_rad_s};
  const ins::AiAxisParams& calibrated = res->params;

  std::vector<double> rate_ref(tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) rate_ref[i] = axis.dot(tr.omega_rad_s[i]);
  const std::vector<double> rate_ai = ins::ai_measured_rate(rate_ref, truth);
  const std::vector<double> theta_ref = ins::integrate_rate(tr.t_s, rate_ref, 0.0);
  auto vs_truth = ins::compare_orientation(tr.t_s, rate_ai, theta_ref, calibrated, nominal);
  if (!vs_truth) return report_error(cmd, fmt::format("{}: {}", a.trajectory, vs_truth.error().message));

  std::optional<ins::OrientationComparison> vs_att;
  if (!tr.rpy_rad.empty() && !ref->omega_in_ned.empty()) {
    auto w =
        ins::axis_rate_from_attitude(tr.t_s, tr.rpy_rad, axis, std::span<const Eigen::Vector3d>(ref->omega_in_ned));
    if (!w) return report_error(cmd, fmt::format("{}: {}", a.trajectory, w.error().message));
    const std::vector<double> theta_att = ins::integrate_rate(tr.t_s, *w, 0.0);
    auto c = ins::compare_orientation(tr.t_s, rate_ai, theta_att, calibrated, nominal);
    if (!c) return report_error(cmd, fmt::format("{}: {}", a.trajectory, c.error().message));
    vs_att = std::move(*c);
  }

  fmt::print("{}: {} samples over {:.1f} s; {} AI, axis [{:g}, {:g}, {:g}] body FRD; net turn about it {:+.2f} deg\n",
             a.trajectory, tr.size(), tr.t_s.back() - tr.t_s.front(), cal::to_string(sc->sensor.geometry), axis.x(),
             axis.y(), axis.z(), (theta_ref.back() - theta_ref.front()) * 57.29577951308232);
  fmt::print("truth (scenario):   eps {:+.4g}, bias {:+.4g} rad/s\n", truth.scale_error, truth.bias_rad_s);
  fmt::print("uncalibrated:       eps {:+.4g}, bias {:+.4g} rad/s (scenario [nominal])\n", nominal.scale_error,
             nominal.bias_rad_s);
  fmt::print("calibrated (R.json): eps {:+.4g} +- {:.2g}, bias {:+.4g} +- {:.2g} rad/s{}\n", calibrated.scale_error,
             res->eps_sigma, calibrated.bias_rad_s, res->bias_sigma_rad_s, res->converged ? "" : " (NOT converged)");
  fmt::print(
      "residual errors:    uncalibrated eps {:+.3g}, bias {:+.3g} rad/s; calibrated eps {:+.3g} ({:.2f} sigma), "
      "bias {:+.3g} rad/s ({:.2f} sigma)\n",
      truth.scale_error - nominal.scale_error, truth.bias_rad_s - nominal.bias_rad_s,
      truth.scale_error - calibrated.scale_error,
      res->eps_sigma > 0 ? std::abs(truth.scale_error - calibrated.scale_error) / res->eps_sigma : 0.0,
      truth.bias_rad_s - calibrated.bias_rad_s,
      res->bias_sigma_rad_s > 0 ? std::abs(truth.bias_rad_s - calibrated.bias_rad_s) / res->bias_sigma_rad_s : 0.0);
  print_comparison("vs integrated reference rate (simulator truth)", *vs_truth);
  const ins::ErrorBudget b_unc = ins::error_budget(tr.t_s, theta_ref, truth, nominal);
  const ins::ErrorBudget b_cal = ins::error_budget(tr.t_s, theta_ref, truth, calibrated);
  print_budget("uncalibrated", b_unc);
  print_budget("calibrated", b_cal);
  fmt::print("  improvement predicted from the residual errors: {:.1f} %\n",
             b_unc.total_rms_rad > 0 ? 100.0 * (1.0 - b_cal.total_rms_rad / b_unc.total_rms_rad) : 0.0);
  if (vs_att)
    print_comparison(fmt::format("vs {}", ref->source), *vs_att);
  else
    fmt::print("vs reference attitude: not available ({} has no roll/pitch/yaw with lat, h, v_n, v_e, v_d)\n",
               a.trajectory);

  if (a.runs > 0) {
    if (!res->all_values)
      return report_error(cmd, res->all_values_missing + " (--runs needs every parameter's estimate)");
    auto mc = cal::shot_orientation_monte_carlo(tr, *sc, cal::from_file_units(*res->all_values), a.runs);
    if (!mc) return report_error(cmd, fmt::format("{}: {}", a.trajectory, mc.error().message));
    fmt::print(
        "from simulated shots ({} runs, seeds {} ... {}; every shot's rate recovered from its measured P): RMS "
        "uncalibrated {:.4f} mrad, calibrated {:.4f} mrad; improvement {:.1f} +- {:.1f} % (paper: {:.0f} %)\n",
        a.runs, sc->noise.seed, sc->noise.seed + static_cast<std::uint64_t>(a.runs) - 1,
        1e3 * mc->mean_rms_uncalibrated_rad, 1e3 * mc->mean_rms_calibrated_rad, mc->mean_improvement_pct,
        mc->sd_improvement_pct, k_paper_improvement_pct);
  }

  if (a.three_axis) {
    const double arw = gyro->arw_rad_per_sqrt_s, walk = gyro->bias_walk_rad_s_per_sqrt_s;
    if (!res->all_values)
      return report_error(cmd, res->all_values_missing + " (--three-axis needs every parameter's estimate)");
    auto mc = cal::three_axis_monte_carlo(tr, *sc, cal::from_file_units(*res->all_values), a.runs, arw, walk);
    if (!mc) return report_error(cmd, fmt::format("{}: {}", a.trajectory, mc.error().message));
    const auto mrad = [](const Eigen::Vector3d& v) {
      return fmt::format("{:.3f} / {:.3f} / {:.3f}", 1e3 * v.x(), 1e3 * v.y(), 1e3 * v.z());
    };
    fmt::print(
        "three-axis strapdown ({} runs; gyro ARW {:g} rad/sqrt(s), bias walk {:g} rad/s/sqrt(s); the AI replaces it "
        "about [{:g}, {:g}, {:g}]): attitude RMS about x / y / z: gyro only {} mrad, AI uncalibrated {} mrad, AI "
        "calibrated {} mrad; improvement about the AI axis {:.1f} +- {:.1f} % (paper: {:.0f} %)\n",
        a.runs, arw, walk, axis.x(), axis.y(), axis.z(), mrad(mc->mean_rms_gyro), mrad(mc->mean_rms_uncalibrated),
        mrad(mc->mean_rms_calibrated), mc->mean_improvement_pct, mc->sd_improvement_pct, k_paper_improvement_pct);
  }

  if (!a.out.empty()) {
    if (auto w = write_file_atomic(a.out, series_csv(*vs_truth, rate_ref, rate_ai, vs_att ? &*vs_att : nullptr)); !w)
      return report_error(cmd, w.error().message);
    fmt::print("series -> {}\n", a.out);
  }
  if (!a.plots.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.plots, ec);
    if (ec) return report_error(cmd, fmt::format("{}: cannot create folder: {}", a.plots, ec.message()));
    OrientationPlotInput in;
    in.title = fmt::format("{} AI, axis [{:g}, {:g}, {:g}]", cal::to_string(sc->sensor.geometry), axis.x(), axis.y(),
                           axis.z());
    in.rate_ref_rad_s = rate_ref;
    in.rate_ai_rad_s = rate_ai;
    in.truth = &*vs_truth;
    in.attitude = vs_att ? &*vs_att : nullptr;
    const auto tracking = std::filesystem::path(a.plots) / "orientation_tracking.png";
    const auto drift = std::filesystem::path(a.plots) / "orientation_drift.png";
    if (auto w = write_orientation_tracking_png(tracking, in); !w) return report_error(cmd, w.error().message);
    if (auto w = write_orientation_drift_png(drift, in); !w) return report_error(cmd, w.error().message);
    fmt::print("plots -> {}, {}\n", tracking.string(), drift.string());
  }
  return 0;
}

}  // namespace

void add_orientation_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<OrientationArgs>();
  CLI::App* cmd =
      root.add_subcommand("orientation",
                          "Orientation accuracy (the paper's 35 % claim): integrate the AI rate with nominal and with "
                          "calibrated parameters and compare with the reference angle");
  cmd->add_option("--trajectory", args->trajectory,
                  "Reference: trajectory CSV (from `ramanbench ins`, with roll/pitch/yaw for the attitude "
                  "comparison) or a KF-GINS truth.nav")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", args->scenario, "Scenario TOML: the AI axis, [truth] and [nominal]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--result", args->result, "R.json written by `ramanbench calibrate` for this scenario")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--plots", args->plots, "Folder for orientation_tracking.png and orientation_drift.png");
  cmd->add_option("--out", args->out,
                  "CSV of the series: t, omega_ref, omega_ai, theta_ref, theta_uncalibrated, theta_calibrated "
                  "[, theta_attitude] (s, rad/s, rad)");
  cmd->add_option("--runs", args->runs,
                  "Also simulate the shots N times (shot noise, seeds from the scenario's) and report the "
                  "improvement as mean +- sigma")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--three-axis", args->three_axis,
                "With --runs: also integrate the attitude about every axis from a strapdown gyro, alone and with the "
                "AI replacing it about its axis (uncalibrated and calibrated)");
  cmd->add_option("--gyro", args->gyro, "The strapdown gyro of --three-axis, ARW:WALK (rad/sqrt(s), rad/s/sqrt(s))")
      ->capture_default_str();
  cmd->callback([args, &run] {
    if (args->three_axis && args->runs == 0) throw CLI::RequiredError("--runs (with --three-axis)");
    run = [args] { return run_orientation(*args); };
  });
}

}  // namespace ramanbench::cli
