// `ramanbench calibrate --measurements M.csv --scenario S.toml --out R.json [--plots DIR]`:
// runs the cascaded EKF over AI shots and writes the result, with PNGs like the paper's
// Fig 7 and Fig 8. A run without a usable estimate (not converged, diverged, fringe-ambiguous,
// or an implausible lambda_opt) still writes R.json with its status, says why, and exits 1. The
// scenario must have a [nominal] table (the filter's priors); the parameters it leaves out take
// the built-in defaults, which R.json names (nominal_defaults).
#include <fmt/core.h>
#include <memory>

#include "cli/calibration_plots.hpp"
#include "cli/commands.hpp"
#include "ramanbench/calibration/report.hpp"
#include "ramanbench/calibration/result_file.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::cli {
namespace {

struct CalibrateArgs {
  std::string measurements, scenario, out, plots;
};

int run_calibrate(const CalibrateArgs& a) {
  namespace cal = calibration;
  auto sc = cal::read_scenario(a.scenario);
  if (!sc) return report_error("calibrate", sc.error().message);
  if (!sc->has_nominal_table)
    return report_error("calibrate", fmt::format("{}: no [nominal] table: the filter's priors (k_eff_per_m, "
                                                 "bias_rad_s, ... and their _sigma) come from it",
                                                 a.scenario));

  auto m = cal::read_measurements_csv(a.measurements);
  if (!m) return report_error("calibrate", m.error().message);
  if (auto ok = cal::check_measurements_match(*m, sc->sensor, a.measurements); !ok)
    return report_error("calibrate", ok.error().message);
  const cal::CascadeResult result = cal::run_cascade(*m, *sc);
  const cal::CalibrationReport rep = cal::make_report(result, *m, *sc);
  if (auto w = cal::write_result(a.out, rep); !w) return report_error("calibrate", w.error().message);
  if (!a.plots.empty()) {
    auto p = write_calibration_plots(a.plots, result, rep, *sc);
    if (!p) return report_error("calibrate", p.error().message);
  }
  fmt::print("k_eff = {:.10g} +- {:.3g} 1/m (eps_k = {:+.3g} +- {:.2g})\n", rep.k_eff_per_m.value,
             rep.k_eff_per_m.sigma, rep.eps_k.value, rep.eps_k.sigma);
  fmt::print("lambda_opt = {:.6f} +- {:.2g} nm ({})\n", rep.lambda_opt_nm.value, rep.lambda_opt_nm.sigma,
             rep.plausibility.plausible ? (rep.plausibility.reason.empty() ? "plausible" : rep.plausibility.reason)
                                        : "IMPLAUSIBLE: " + rep.plausibility.reason);
  fmt::print("bias = {:.4g} +- {:.2g} rad/s; mean NIS {:.3f} in [{:.3f}, {:.3f}]; {} shots, {} gated, {} ambiguous\n",
             rep.bias_rad_s.value, rep.bias_rad_s.sigma, rep.mean_nis, rep.nis_bounds.first, rep.nis_bounds.second,
             rep.shots, rep.gated, rep.ambiguous);
  if (rep.noise_adaptive)
    fmt::print("read-out noise {:.3f} +- {:.2g} x the [filter] assumption\n", rep.noise_scale.value,
               rep.noise_scale.sigma);
  // A run that is not usable says why in its one error line; its warnings are in R.json.
  if (rep.status == cal::CascadeStatus::converged)
    for (const auto& w : rep.warnings) fmt::print(stderr, "ramanbench calibrate: warning: {}\n", w);
  fmt::print("status {} -> {}\n", cal::to_string(rep.status), a.out);
  if (rep.status != cal::CascadeStatus::converged)
    return report_error("calibrate",
                        fmt::format("{}: {}: no usable estimate{}{}", a.measurements, cal::to_string(rep.status),
                                    rep.reason.empty() ? "" : ": ", rep.reason));
  if (!rep.plausibility.plausible)
    return report_error("calibrate",
                        fmt::format("{}: lambda_opt IMPLAUSIBLE: {}", a.measurements, rep.plausibility.reason));
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = root.add_subcommand("calibrate",
                                      "Estimate the AI sensor's bias and parameters with the cascaded "
                                      "EKF, and the optimal Raman wavelength");
  cmd->add_option("--measurements", args->measurements, "Measurement CSV from simulate-ai")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", args->scenario, "Scenario TOML (its [nominal] priors; [truth] for error reports)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Result JSON to write (atomically)")->required();
  cmd->add_option("--plots", args->plots, "Folder for the PNG plots (estimates like Fig 7, sensitivity like Fig 8)");
  cmd->callback([args, &run] { run = [args] { return run_calibrate(*args); }; });
}

}  // namespace ramanbench::cli
