// fit_peaks: groups overlapping guesses, fits each group in its own window with MINPACK's
// Levenberg–Marquardt (Eigen's port of lmder, the algorithm behind scipy's curve_fit without
// bounds; bounds as lmfit adds them, by MINUIT's transforms), then derives areas, standard
// errors as curve_fit does (s^2 (J^T J)^-1) and SNRs.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <Eigen/SVD>
#include <unsupported/Eigen/NonLinearOptimization>

#include "peak_fit_model.hpp"
#include "ramanbench/spectra/peak_fit.hpp"

namespace ramanbench::spectra {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

Result<void> check_input(std::span<const double> x, std::span<const double> y, std::span<const PeakGuess> guesses,
                         const PeakFitOptions& o) {
  if (x.size() != y.size()) return fail(Errc::invalid_argument, "x, y: lengths differ");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      return fail(Errc::invalid_argument, "x, y: sample " + std::to_string(i) + " is not finite");
  }
  for (std::size_t i = 2; i < x.size(); ++i) {
    if ((x[i] - x[i - 1]) * (x[1] - x[0]) <= 0)
      return fail(Errc::invalid_argument, "x: not strictly monotonic at sample " + std::to_string(i));
  }
  for (std::size_t k = 0; k < guesses.size(); ++k) {
    const auto& g = guesses[k];
    if (!std::isfinite(g.center) || !std::isfinite(g.height) || !(g.fwhm > 0) || !std::isfinite(g.fwhm)) {
      return fail(Errc::invalid_argument,
                  "guesses[" + std::to_string(k) + "]: needs finite center and height and a positive fwhm");
    }
  }
  if (!(o.group_gap_fwhm >= 0) || !(o.window_fwhm > 0))
    return fail(Errc::invalid_argument, "group_gap_fwhm, window_fwhm: must be >= 0 and > 0");
  if (o.max_evaluations < 0) return fail(Errc::invalid_argument, "max_evaluations: must be 0 (default) or positive");
  return {};
}

// Guesses in order of centre, cut where the gap to the next one reaches group_gap_fwhm mean FWHMs.
std::vector<std::vector<std::size_t>> group_guesses(std::span<const PeakGuess> g, double gap_fwhm) {
  std::vector<std::size_t> order(g.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g[a].center < g[b].center; });
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const bool joins = i > 0 && g[order[i]].center - g[order[i - 1]].center <
                                    gap_fwhm * 0.5 * (g[order[i]].fwhm + g[order[i - 1]].fwhm);
    if (!joins) groups.emplace_back();
    groups.back().push_back(order[i]);
  }
  return groups;
}

struct Solved {
  Eigen::VectorXd p;
  Eigen::MatrixXd covariance;
  double ssr = 0;
  int evaluations = 0;
  bool converged = false;
};

// One LM run from `start` (bounded parameters), then the covariance s^2 (J^T J)^-1 of the
// bounded parameters through an SVD of their Jacobian, with directions the data do not
// determine given infinite variance.
Solved solve(const detail::GroupModel& model, const Eigen::VectorXd& start, int max_evaluations) {
  detail::GroupFunctor f{&model};
  Eigen::LevenbergMarquardt<detail::GroupFunctor, double> lm(f);
  lm.parameters.maxfev = max_evaluations > 0 ? max_evaluations : 100 * (model.parameter_count() + 1);
  Eigen::VectorXd q = model.to_internal(start);
  const auto status = lm.minimize(q);
  Solved s;
  s.p = model.to_external(q);
  s.evaluations = static_cast<int>(lm.nfev);
  s.converged = status >= Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall &&
                status <= Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
  Eigen::VectorXd r;
  model.evaluate(s.p, &r, nullptr);
  for (Eigen::Index i = 0; i < r.size(); ++i) r[i] -= model.y[static_cast<std::size_t>(i)];
  s.ssr = r.squaredNorm();
  Eigen::MatrixXd jac;
  model.evaluate(s.p, nullptr, &jac);
  const Eigen::Index n = jac.rows();
  const Eigen::Index m = jac.cols();
  const double s2 = n > m ? s.ssr / static_cast<double>(n - m) : infinity;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac, Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const double cutoff =
      std::numeric_limits<double>::epsilon() * static_cast<double>(std::max(n, m)) * (sv.size() ? sv[0] : 0.0);
  Eigen::VectorXd inv_sq(m);
  bool degenerate = false;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (sv[i] > cutoff)
      inv_sq[i] = 1.0 / (sv[i] * sv[i]);
    else {
      inv_sq[i] = 0.0;
      degenerate = true;
    }
  }
  s.covariance = svd.matrixV() * inv_sq.asDiagonal() * svd.matrixV().transpose() * s2;
  if (degenerate) s.covariance.setConstant(infinity);  // as curve_fit: undetermined, not small
  return s;
}

Estimate estimate(const Solved& s, Eigen::Index i) { return {s.p[i], std::sqrt(s.covariance(i, i))}; }

// One group: its members, window [begin, end), model and latest solution.
struct GroupState {
  std::vector<std::size_t> members;
  std::size_t begin = 0;
  std::size_t end = 0;
  detail::GroupModel model;
  Solved solved;
  std::string unfittable;          // why the group is not fitted; empty when it is
  std::vector<PeakGuess> guesses;  // of the members, for the bound check's scales
  [[nodiscard]] bool fitted() const { return unfittable.empty(); }
};

std::string_view model_name(PeakShape shape, LocalBackground background) {
  if (background == LocalBackground::none)
    return shape == PeakShape::gaussian ? "gaussian" : shape == PeakShape::lorentzian ? "lorentzian" : "pseudo-voigt";
  if (background == LocalBackground::constant)
    return shape == PeakShape::gaussian     ? "gaussian on a constant background"
           : shape == PeakShape::lorentzian ? "lorentzian on a constant background"
                                            : "pseudo-voigt on a constant background";
  return shape == PeakShape::gaussian     ? "gaussian on a linear background"
         : shape == PeakShape::lorentzian ? "lorentzian on a linear background"
                                          : "pseudo-voigt on a linear background";
}

Result<GroupState> prepare_group(std::span<const double> x, std::span<const double> y,
                                 std::span<const PeakGuess> guesses, std::vector<std::size_t> members,
                                 const PeakFitOptions& o) {
  GroupState g;
  const PeakGuess& first = guesses[members.front()];
  const PeakGuess& last = guesses[members.back()];
  const double lo = first.center - o.window_fwhm * first.fwhm;
  const double hi = last.center + o.window_fwhm * last.fwhm;
  // Window = samples with lo <= x <= hi; x is monotonic so they are contiguous.
  const bool increasing = x.size() < 2 || x[1] > x[0];
  while (g.begin < x.size() && (increasing ? x[g.begin] < lo : x[g.begin] > hi)) ++g.begin;
  g.end = g.begin;
  while (g.end < x.size() && lo <= x[g.end] && x[g.end] <= hi) ++g.end;

  detail::GroupModel& m = g.model;
  m.shape = o.shape;
  m.background = o.background;
  m.eta_free.assign(members.size(), o.shape == PeakShape::pseudo_voigt ? 1 : 0);
  m.eta_fixed.assign(members.size(), o.eta_guess);
  for (auto k : members) g.guesses.push_back(guesses[k]);
  const std::size_t needed = static_cast<std::size_t>(m.parameter_count()) + 1;
  // A window too short for the model (a line at the spectrum's edge, or lines only a sample
  // or two wide) grows one sample at a time on alternate sides, into the spectrum, until it
  // holds parameters + 1 samples. Only a spectrum shorter than that leaves the group unfitted.
  for (bool left = true; g.end - g.begin < needed && (g.begin > 0 || g.end < x.size()); left = !left) {
    if ((left && g.begin > 0) || g.end == x.size())
      --g.begin;
    else
      ++g.end;
  }
  m.x.assign(x.begin() + static_cast<std::ptrdiff_t>(g.begin), x.begin() + static_cast<std::ptrdiff_t>(g.end));
  m.y.assign(y.begin() + static_cast<std::ptrdiff_t>(g.begin), y.begin() + static_cast<std::ptrdiff_t>(g.end));
  if (m.x.size() < needed) {
    g.unfittable = fmt::format("not fitted: the spectrum has {} samples where {} needs {}{}", m.x.size(),
                               model_name(o.shape, o.background), needed,
                               members.size() > 1 ? fmt::format(" for {} lines", members.size()) : "");
    g.members = std::move(members);
    return g;
  }
  m.x_reference = 0.5 * (m.x.front() + m.x.back());
  // Bounds: a centre moves at most one guessed FWHM, a width stays between a quarter of the
  // sample spacing and twice the window, heights stay positive (Raman lines), eta in [0, 1].
  const auto np = static_cast<std::size_t>(m.parameter_count());
  m.lower.assign(np, -infinity);
  m.upper.assign(np, infinity);
  const double spacing = std::abs(m.x.back() - m.x.front()) / static_cast<double>(m.x.size() - 1);
  for (std::size_t k = 0; k < members.size(); ++k) {
    const PeakGuess& guess = guesses[members[k]];
    const auto at = static_cast<std::size_t>(m.peak_offset(k));
    m.lower[at] = guess.center - guess.fwhm;
    m.upper[at] = guess.center + guess.fwhm;
    m.lower[at + 1] = 0.25 * spacing;
    m.upper[at + 1] = std::max(2.0 * o.window_fwhm * guess.fwhm, 2.0 * spacing);
    m.lower[at + 2] = 0.0;
    if (m.shape == PeakShape::pseudo_voigt) {
      m.lower[at + 3] = 0.0;
      m.upper[at + 3] = 1.0;
    }
  }
  g.members = std::move(members);
  return g;
}

// Start values: background through the window's ends (for a constant, the lower end),
// heights above it, the guessed centres and widths.
Eigen::VectorXd start_from_guesses(const GroupState& g, std::span<const PeakGuess> guesses, const PeakFitOptions& o) {
  const detail::GroupModel& m = g.model;
  Eigen::VectorXd p(m.parameter_count());
  const double y_first = m.y.front();
  const double y_last = m.y.back();
  double offset = 0;
  double slope = 0;
  if (o.background == LocalBackground::constant) offset = std::min(y_first, y_last);
  if (o.background == LocalBackground::linear) {
    offset = 0.5 * (y_first + y_last);
    slope = (y_last - y_first) / (m.x.back() - m.x.front());
  }
  if (m.background_parameters() >= 1) p[0] = offset;
  if (m.background_parameters() == 2) p[1] = slope;
  for (std::size_t k = 0; k < g.members.size(); ++k) {
    const PeakGuess& guess = guesses[g.members[k]];
    const Eigen::Index at = m.peak_offset(k);
    p[at] = guess.center;
    p[at + 1] =
        std::clamp(guess.fwhm, m.lower[static_cast<std::size_t>(at) + 1], m.upper[static_cast<std::size_t>(at) + 1]);
    // Inside the bound (at it the transform's slope vanishes and the fit could not move).
    const double above = guess.height - (offset + slope * (guess.center - m.x_reference));
    p[at + 2] = std::max(above, 0.5 * std::abs(guess.height) + 1e-12);
    if (m.shape == PeakShape::pseudo_voigt) p[at + 3] = std::clamp(o.eta_guess, 0.01, 0.99);
  }
  return p;
}

void fit_group(GroupState& g, const Eigen::VectorXd& start, const PeakFitOptions& o) {
  g.solved = solve(g.model, start, o.max_evaluations);
}

// What a reader of the fit should know about line k of a fitted group: convergence, and each
// parameter that ended on its bound (within 1e-6 of the bound's scale: the bounded interval,
// or for the height the guessed height).
std::string line_status(const GroupState& g, std::size_t k) {
  const detail::GroupModel& m = g.model;
  const Eigen::VectorXd& p = g.solved.p;
  std::vector<std::string> notes;
  if (!g.solved.converged) notes.push_back(fmt::format("not converged after {} evaluations", g.solved.evaluations));
  const auto at = static_cast<std::size_t>(m.peak_offset(k));
  auto check = [&](std::size_t i, const char* name, double scale) {
    const double tol = 1e-6 * scale;
    if (std::isfinite(m.lower[i]) && p[static_cast<Eigen::Index>(i)] - m.lower[i] <= tol)
      notes.push_back(fmt::format("{} at its lower bound", name));
    else if (std::isfinite(m.upper[i]) && m.upper[i] - p[static_cast<Eigen::Index>(i)] <= tol)
      notes.push_back(fmt::format("{} at its upper bound", name));
  };
  check(at, "center", m.upper[at] - m.lower[at]);
  check(at + 1, "fwhm", m.upper[at + 1] - m.lower[at + 1]);
  check(at + 2, "height", std::max(std::abs(g.guesses[k].height), std::numeric_limits<double>::min()));
  if (m.shape == PeakShape::pseudo_voigt && m.eta_free[k]) {
    const double eta = p[static_cast<Eigen::Index>(at + 3)];
    if (eta <= 1e-6)
      notes.push_back("eta at 0 (pure Gaussian)");
    else if (eta >= 1.0 - 1e-6)
      notes.push_back("eta at 1 (pure Lorentzian)");
  }
  if (notes.empty()) return "ok";
  std::string out;
  for (const auto& n : notes) out += (out.empty() ? "" : "; ") + n;
  return out;
}

// The fitted lines of a group (no background) at x. Lines more than 100 FWHM away are
// skipped: a Lorentzian there is below 2.5e-5 of its height, far under any noise.
double lines_at(const GroupState& g, double x) {
  double v = 0;
  if (!g.fitted()) return v;
  for (std::size_t k = 0; k < g.members.size(); ++k) {
    const Eigen::Index at = g.model.peak_offset(k);
    const Eigen::VectorXd& p = g.solved.p;
    if (std::abs(x - p[at]) > 100.0 * std::abs(p[at + 1])) continue;
    v += peak_profile(PeakShape::pseudo_voigt, x, p[at], p[at + 1], p[at + 2], g.model.eta_of(p, k));
  }
  return v;
}

void report_group(const GroupState& g, std::size_t group_index, PeakFitResult& out) {
  const Solved& s = g.solved;
  const detail::GroupModel& m = g.model;
  PeakGroupFit group;
  group.first_sample = g.begin;
  group.last_sample = g.end > g.begin ? g.end - 1 : g.begin;
  group.x_reference = m.x_reference;
  group.members = g.members;
  if (!g.fitted()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Estimate none{nan, nan};
    group.background_offset = group.background_slope = none;
    group.residual_rms = nan;
    for (auto member : g.members) {
      FittedPeak& fp = out.peaks[member];
      fp.group = group_index;
      fp.center = fp.fwhm = fp.height = fp.area = fp.eta = none;
      fp.fitted = false;
      fp.status = g.unfittable;
    }
    out.groups.push_back(std::move(group));
    return;
  }
  if (m.background_parameters() >= 1) group.background_offset = estimate(s, 0);
  if (m.background_parameters() == 2) group.background_slope = estimate(s, 1);
  group.degrees_of_freedom = m.x.size() - static_cast<std::size_t>(m.parameter_count());
  group.residual_rms = std::sqrt(s.ssr / static_cast<double>(m.x.size()));
  group.evaluations = s.evaluations;
  group.converged = s.converged;
  for (std::size_t k = 0; k < g.members.size(); ++k) {
    const Eigen::Index at = m.peak_offset(k);
    FittedPeak& fp = out.peaks[g.members[k]];
    fp.group = group_index;
    fp.status = line_status(g, k);
    fp.center = estimate(s, at);
    fp.fwhm = estimate(s, at + 1);
    fp.fwhm.value = std::abs(fp.fwhm.value);  // the profiles depend on fwhm^2 only
    fp.height = estimate(s, at + 2);
    const bool free_eta = m.shape == PeakShape::pseudo_voigt && m.eta_free[k];
    fp.eta = free_eta ? estimate(s, at + 3) : Estimate{m.eta_of(s.p, k), 0.0};
    // Area = h * |w| * a(eta): first-order propagation through its gradient in (w, h, eta).
    const double a_eta = std::numbers::pi / 2.0 - std::sqrt(std::numbers::pi / (4.0 * std::numbers::ln2));
    const double per_hw = peak_area(m.shape, 1.0, 1.0, fp.eta.value);
    fp.area.value = peak_area(m.shape, fp.fwhm.value, fp.height.value, fp.eta.value);
    const Eigen::Vector3d grad(fp.height.value * per_hw * (s.p[at + 1] < 0 ? -1.0 : 1.0), fp.fwhm.value * per_hw,
                               fp.height.value * fp.fwhm.value * a_eta);
    const Eigen::Index n_sub = free_eta ? 3 : 2;
    const Eigen::MatrixXd cov = s.covariance.block(at + 1, at + 1, n_sub, n_sub);
    const Eigen::VectorXd gv = grad.head(n_sub);
    fp.area.std_error = std::isfinite(cov.sum()) ? std::sqrt(std::max(0.0, gv.dot(cov * gv))) : infinity;
  }
  out.groups.push_back(std::move(group));
}

}  // namespace

Result<PeakFitResult> fit_peaks(std::span<const double> x, std::span<const double> y,
                                std::span<const PeakGuess> guesses, const PeakFitOptions& o) {
  if (auto ok = check_input(x, y, guesses, o); !ok) return tl::unexpected(ok.error());
  std::vector<GroupState> groups;
  for (auto& members : group_guesses(guesses, o.group_gap_fwhm)) {
    auto g = prepare_group(x, y, guesses, std::move(members), o);
    if (!g) return tl::unexpected(g.error());
    groups.push_back(std::move(*g));
  }
  for (auto& g : groups)
    if (g.fitted()) fit_group(g, start_from_guesses(g, guesses, o), o);

  if (o.subtract_other_groups && groups.size() > 1) {
    // Second pass: each window minus the other groups' fitted lines, whose (Lorentzian)
    // tails would otherwise bias it, warm-started from the first pass. Groups already
    // refitted contribute their new lines (Gauss–Seidel), which converges faster.
    std::vector<Eigen::VectorXd> first_pass;
    for (const auto& g : groups) first_pass.push_back(g.solved.p);
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      GroupState& g = groups[gi];
      if (!g.fitted()) continue;
      double largest = 0;
      for (std::size_t i = 0; i < g.model.x.size(); ++i) {
        double others = 0;
        for (std::size_t hj = 0; hj < groups.size(); ++hj) {
          if (hj != gi) others += lines_at(groups[hj], g.model.x[i]);
        }
        g.model.y[i] = y[g.begin + i] - others;
        largest = std::max(largest, std::abs(others));
      }
      // Tails far below the group's own misfit cannot move it: keep the first fit.
      const double rms = std::sqrt(g.solved.ssr / static_cast<double>(g.model.x.size()));
      if (largest > 1e-3 * rms) fit_group(g, first_pass[gi], o);
    }
  }

  PeakFitResult out;
  out.peaks.resize(guesses.size());
  // Residual for the noise estimate: y minus every group's lines and, inside windows, the
  // mean of the overlapping windows' backgrounds.
  std::vector<double> residual(y.begin(), y.end());
  std::vector<double> background_sum(y.size(), 0.0);
  std::vector<int> background_count(y.size(), 0);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const GroupState& g = groups[gi];
    report_group(g, gi, out);
    if (!g.fitted()) continue;
    for (std::size_t i = 0; i < x.size(); ++i) residual[i] -= lines_at(g, x[i]);
    const Eigen::VectorXd& p = g.solved.p;
    for (std::size_t i = g.begin; i < g.end; ++i) {
      const double bg = (g.model.background_parameters() >= 1 ? p[0] : 0.0) +
                        (g.model.background_parameters() == 2 ? p[1] * (x[i] - g.model.x_reference) : 0.0);
      background_sum[i] += bg;
      ++background_count[i];
    }
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (background_count[i]) residual[i] -= background_sum[i] / background_count[i];
  }
  out.noise = noise_sigma(residual);
  for (auto& fp : out.peaks)
    fp.snr = !fp.fitted      ? std::numeric_limits<double>::quiet_NaN()
             : out.noise > 0 ? fp.height.value / out.noise
                             : infinity;
  return out;
}

}  // namespace ramanbench::spectra
