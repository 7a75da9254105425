// Fig 7- and Fig 8-like PNGs of a calibration run, drawn with the core chart module.
#include "cli/calibration_plots.hpp"

#include <cmath>
#include <fmt/core.h>

#include "ramanbench/core/chart.hpp"

namespace ramanbench::cli {

namespace cal = calibration;
namespace fs = std::filesystem;

namespace {
// Display scale and unit of each parameter (k_parameter_names order): readable numbers.
struct Display {
  const char* title;
  const char* unit;
  double scale;
};
constexpr std::array<Display, 12> k_display{{{"k_eff", "1/m", 1.0},
                                             {"two-photon detuning delta", "Hz", 1.0},
                                             {"one-photon detuning Delta", "GHz", 1e-9},
                                             {"Rabi frequency Omega_eff", "kHz", 1e-3},
                                             {"laser phase offset phi_L", "mrad", 1e3},
                                             {"contrast C0", "1", 1.0},
                                             {"offset P0", "1", 1.0},
                                             {"pulse-length error eps_tau", "1", 1.0},
                                             {"residual acceleration a_k", "um/s^2", 1e6},
                                             {"transverse velocity v", "mm/s", 1e3},
                                             {"cloud position x", "mm", 1e3},
                                             {"rate bias b", "urad/s", 1e6}}};

core::Chart parameter_chart(const cal::CascadeResult& r, const cal::CalibrationReport& rep, std::size_t i) {
  core::Chart c;
  const auto& p = rep.parameters[i];
  const Display& d = k_display[i];
  // k_eff is shown as its deviation from the prior, in ppm, so the band is visible.
  const bool ppm = i == 0;
  const double ref = ppm ? p.prior_value : 0.0;
  const double scale = ppm ? 1e6 / p.prior_value : d.scale;
  c.title = fmt::format("{}{}", d.title, p.calibrated ? "" : " (not calibrated)");
  c.x_label = "time since first shot (s)";
  c.y_label = ppm ? "k_eff - prior (ppm)" : fmt::format("{} ({})", d.title, d.unit);
  core::FillBand band{"+-1 sigma", {}, {}, {}, core::k_palette[5]};
  core::LineSeries est{"estimate", {}, {}, core::k_palette[0], 2, false};
  const double t0 = r.shots.empty() ? 0.0 : r.shots.front().t_s;
  for (std::size_t k = 0; k < r.value.size(); ++k) {
    const double t = r.shots[k].t_s - t0;
    const double v = (r.value[k][i] - ref) * scale, s = r.sigma[k][i] * std::abs(scale);
    core::add_estimate_point(est, band, t, v, s);
  }
  c.bands.push_back(band);
  c.series.push_back(est);
  if (p.truth) c.hlines.push_back({(*p.truth - ref) * scale, "truth", core::k_palette[1]});
  if (p.converged_at_s) c.vlines.push_back({*p.converged_at_s, "settled", core::k_palette[6]});
  if (p.reached_truth_at_s) c.vlines.push_back({*p.reached_truth_at_s, "reached truth", core::k_palette[1]});
  // Zoom on the end of the run: the first shots' prior band would flatten the rest.
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = band.x.size() / 10; k < band.x.size(); ++k) {
    lo = std::min(lo, band.lo[k]);
    hi = std::max(hi, band.hi[k]);
  }
  if (p.truth) {
    lo = std::min(lo, (*p.truth - ref) * scale);
    hi = std::max(hi, (*p.truth - ref) * scale);
  }
  if (hi > lo) c.y_range = std::pair{lo - 0.15 * (hi - lo), hi + 0.15 * (hi - lo)};
  return c;
}

std::vector<core::Chart> sensitivity_charts(const cal::CalibrationReport& rep) {
  const auto& s = rep.sensitivity;
  const double k_nom = cal::k_nominal_k_eff_per_m, k_hat = rep.k_eff_per_m.value;  // Rb-87 D2, as in R.json
  core::Chart rate{"rate scale factor vs T", "T (ms)", "S_Omega (rad per rad/s)", {}, {}, {}, {}, {}, {}, {}, true};
  core::Chart inertial{"acceleration (MZ, k T^2) and jerk (butterfly, k T^3/4)",
                       "T (ms)",
                       "rad per m/s^2 (MZ) / rad per m/s^3 (butterfly)",
                       {},
                       {},
                       {},
                       {},
                       {},
                       {},
                       {},
                       true};
  core::Chart noise{"rate noise vs T", "T (ms)", "rad/s/sqrt(Hz)", {}, {}, {}, {}, {}, {}, {}, true};
  const double phase_noise = s.mach_zehnder.rate_noise_rad_s_per_sqrt_hz.nominal *
                             s.mach_zehnder.rate_rad_per_rad_s.nominal / std::sqrt(s.cycle_s);
  int colour = 0;
  for (auto g : {cal::Geometry::mach_zehnder, cal::Geometry::butterfly}) {
    for (bool estimated : {false, true}) {
      const double k = estimated ? k_hat : k_nom;
      const std::string label = fmt::format("{} {} k_eff", cal::to_string(g), estimated ? "estimated" : "nominal");
      core::LineSeries a{label, {}, {}, core::k_palette[static_cast<std::size_t>(colour)], 2, !estimated};
      core::LineSeries b = a, n = a;
      for (double T_ms = 5; T_ms <= 200.0001; T_ms += 5) {
        const auto gs =
            cal::sensitivity_of(g, k_nom, k, 0, T_ms * 1e-3, s.velocity_mps, s.g_mps2, s.cycle_s, phase_noise);
        a.x.push_back(T_ms);
        a.y.push_back(gs.rate_rad_per_rad_s.estimated);
        b.x.push_back(T_ms);
        b.y.push_back(gs.inertial_rad.estimated);
        n.x.push_back(T_ms);
        n.y.push_back(gs.rate_noise_rad_s_per_sqrt_hz.estimated);
      }
      rate.series.push_back(a);
      inertial.series.push_back(b);
      noise.series.push_back(n);
    }
    ++colour;
  }
  for (auto* c : {&rate, &inertial, &noise}) c->vlines.push_back({s.T_s * 1e3, "this sensor's T", core::k_palette[6]});
  return {rate, inertial, noise};
}

core::Chart innovation_chart(const cal::CascadeResult& r) {
  core::Chart c{"innovations and the 3-sigma gate",
                "time since first shot (s)",
                "z - h (probability)",
                {},
                {},
                {},
                {},
                {},
                {},
                {},
                false};
  const double t0 = r.shots.empty() ? 0.0 : r.shots.front().t_s;
  core::FillBand gate{"+-3 sqrt(S)", {}, {}, {}, core::k_palette[5]};
  core::LineSeries y{"innovation", {}, {}, core::k_palette[0], 1, false};
  for (const auto& s : r.shots) {
    gate.x.push_back(s.t_s - t0);
    gate.lo.push_back(-3 * std::sqrt(s.variance));
    gate.hi.push_back(3 * std::sqrt(s.variance));
    y.x.push_back(s.t_s - t0);
    y.y.push_back(s.innovation);
    if (s.use != cal::ShotUse::updated)
      c.marks.push_back(
          {s.t_s - t0, s.innovation, s.use == cal::ShotUse::gated ? "gated" : "ambiguous", core::k_palette[1]});
  }
  c.bands.push_back(gate);
  c.series.push_back(y);
  if (c.marks.size() > 20) c.marks.resize(20);  // enough to see where; the counts are in R.json
  return c;
}
}  // namespace

Result<std::vector<fs::path>> write_calibration_plots(const fs::path& dir, const cal::CascadeResult& result,
                                                      const cal::CalibrationReport& report, const cal::Scenario&) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(Errc::io_error, fmt::format("{}: cannot create folder: {}", dir.string(), ec.message()));
  if (result.value.empty()) return fail(Errc::invalid_argument, "no shots to plot");
  std::vector<core::Chart> params;
  for (std::size_t i = 0; i < report.parameters.size(); ++i) params.push_back(parameter_chart(result, report, i));
  std::vector<fs::path> out{dir / "estimates.png", dir / "sensitivity.png", dir / "innovations.png"};
  if (auto w = core::write_chart_grid_png(out[0], params, 3, 620, 380); !w) return tl::unexpected(w.error());
  if (auto w = core::write_chart_grid_png(out[1], sensitivity_charts(report), 3, 620, 420); !w)
    return tl::unexpected(w.error());
  if (auto w = core::write_chart_png(out[2], innovation_chart(result), 1200, 500); !w) return tl::unexpected(w.error());
  return out;
}

}  // namespace ramanbench::cli
