// Batch Whittaker baselines: one SIMD lane per spectrum. Each lane runs its own copy of the
// single-spectrum iteration (same update rules, own iteration count and stopping); a lane
// whose spectrum has finished is refilled with the next one at once, so the registers stay
// full however uneven the iteration counts are.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "ramanbench/spectra/whittaker.hpp"
#include "banded_arena.hpp"
#include "whittaker_common.hpp"

namespace ramanbench::spectra {
namespace {

using detail::IterationParams;
using detail::LaneKernels;

enum class Kind { asls, arpls, airpls };

struct Config {
  Kind kind = Kind::arpls;
  IterationParams it;
  double p = 0;  // asls
};

struct Lane {
  std::ptrdiff_t spectrum = -1;  // -1: idle
  int solves = 0;
  double y_l1 = 0;
  std::vector<double> history;
};

Result<void> validate_batch(std::span<const std::span<const double>> ys, const IterationParams& it) {
  const std::size_t n = ys.front().size();
  for (std::size_t k = 0; k < ys.size(); ++k) {
    if (ys[k].size() != n) {
      return fail(Errc::invalid_argument,
                  fmt::format("ys[{}]: {} points, expected {} (one length per batch)", k, ys[k].size(), n));
    }
    if (auto ok = detail::validate(ys[k], it, fmt::format("ys[{}]", k)); !ok) return ok;
  }
  return {};
}

Result<BaselineResult> run_single(std::span<const double> y, const Config& cfg) {
  const auto& it = cfg.it;
  switch (cfg.kind) {
    case Kind::asls: {
      auto a = detail::with_iteration<AslsParams>(it);
      a.p = cfg.p;
      return asls(y, a);
    }
    case Kind::arpls: return arpls(y, detail::with_iteration<ArplsParams>(it));
    case Kind::airpls: return airpls(y, detail::with_iteration<AirplsParams>(it));
  }
  return fail(Errc::invalid_argument, "batch: unknown method");
}

// Spectra that finished their iteration wait here, one lane each, for the LAPACK-order
// final solve (Fidelity::lapack_final_solve), which runs once all lanes are taken.
class PolishQueue {
 public:
  // `arena`: 6 arrays of padded(n * lanes) doubles owned by the caller.
  PolishQueue(std::size_t n, std::size_t lanes, const detail::LaneKernels& k, detail::PenaltyRows pen, double* arena)
      : n_(n),
        lanes_(lanes),
        stride_(detail::padded(n * lanes)),
        k_(k),
        pen_(pen),
        arena_(arena),
        spectrum_(lanes),
        solves_(lanes),
        history_(lanes),
        converged_(lanes) {}

  // Copies lane `j` of the interleaved weights (stride `stride`) and the spectrum itself.
  void push(std::size_t spectrum, const double* w, std::size_t j, std::size_t stride, std::span<const double> y,
            int solves, std::vector<double> history, bool converged, std::vector<BaselineResult>& out, double lam) {
    double* pw = arena_;
    double* py = pw + stride_;
    for (std::size_t r = 0; r < n_; ++r) {
      pw[r * lanes_ + used_] = w[r * stride + j];
      py[r * lanes_ + used_] = y[r];
    }
    spectrum_[used_] = spectrum;
    solves_[used_] = solves;
    history_[used_] = std::move(history);
    converged_[used_] = converged;
    if (++used_ == lanes_) flush(out, lam);
  }

  void flush(std::vector<BaselineResult>& out, double lam) {
    if (used_ == 0) return;
    double* pw = arena_;
    double* py = pw + stride_;
    double* c0 = py + stride_;
    double* c1 = c0 + stride_;
    double* c2 = c1 + stride_;
    double* z = c2 + stride_;
    for (std::size_t j = used_; j < lanes_; ++j) {  // idle lanes: a harmless system
      for (std::size_t r = 0; r < n_; ++r) {
        pw[r * lanes_ + j] = 1.0;
        py[r * lanes_ + j] = 0.0;
      }
    }
    k_.batch_lapack(pw, py, pen_, n_, c0, c1, c2, z);
    for (std::size_t j = 0; j < used_; ++j) {
      std::vector<double> baseline(n_);
      for (std::size_t r = 0; r < n_; ++r) baseline[r] = z[r * lanes_ + j];
      out[spectrum_[j]] =
          detail::make_result(std::move(baseline), solves_[j], std::move(history_[j]), converged_[j], lam);
    }
    used_ = 0;
  }

 private:
  std::size_t n_, lanes_, stride_;
  const detail::LaneKernels& k_;
  detail::PenaltyRows pen_;
  double* arena_;
  std::vector<std::size_t> spectrum_;
  std::vector<int> solves_;
  std::vector<std::vector<double>> history_;
  std::vector<bool> converged_;
  std::size_t used_ = 0;
};

class LaneBatch {
 public:
  LaneBatch(std::span<const std::span<const double>> ys, const Config& cfg, const LaneKernels& k)
      : ys_(ys),
        cfg_(cfg),
        k_(k),
        n_(ys.front().size()),
        lanes_(k.batch_lanes),
        penalty_(detail::difference_penalty(n_, 2, cfg.it.lam)),
        pen_{penalty_.band(0), penalty_.band(1), penalty_.band(2)},
        lane_(lanes_),
        arena_(new double[12 * detail::padded(n_ * lanes_)]),
        polish_(n_, lanes_, k, pen_, arena_.get() + 6 * detail::padded(n_ * lanes_)) {
    double* a = arena_.get();
    for (double** v : {&y_, &w_, &wn_, &l1_, &invd_, &fz_}) {
      *v = a;
      a += detail::padded(n_ * lanes_);
    }
    for (auto* v : {&cnt_, &sn_, &sa_, &mean_, &ss_, &off_, &sc_, &d2_, &o2_}) v->assign(lanes_, 0.0);
    results_.resize(ys.size());
    rerun_.assign(ys.size(), Rerun::no);
  }

  Result<std::vector<BaselineResult>> run() {
    for (std::size_t g = 0; g < lanes_; g += k_.width) load_group(g);
    while (active_ > 0) {
      k_.batch_forward(w_, y_, pen_, n_, l1_, invd_, fz_);
      k_.batch_backward(l1_, invd_, fz_, pen_.sub2, n_, fz_);
      finishing_.clear();
      switch (cfg_.kind) {
        case Kind::asls: step_asls(); break;
        case Kind::arpls: step_arpls(); break;
        case Kind::airpls: step_airpls(); break;
      }
      // w_ still holds the weights each lane solved with; wn_ the next ones.
      for (const auto& f : finishing_) finish(f.lane, f.converged, f.rerun);
      std::swap(w_, wn_);
      // A register's worth of lanes is refilled once half of them are free: one row-major pass
      // over the group's cache lines instead of a strided column (a line per row) per
      // spectrum; waiting for all of them would idle lanes where iteration counts vary.
      for (const auto& f : finishing_) {
        const std::size_t g = f.lane / k_.width * k_.width;
        std::size_t idle = 0;
        for (std::size_t j = g; j < g + k_.width; ++j) idle += lane_[j].spectrum < 0 ? 1 : 0;
        if (next_ < ys_.size() && 2 * idle >= k_.width) load_group(g);
      }
    }
    polish_.flush(results_, cfg_.it.lam);
    for (std::size_t s = 0; s < ys_.size(); ++s) {
      if (rerun_[s] == Rerun::no) continue;
      Config again = cfg_;
      if (rerun_[s] == Rerun::reference) again.it.backend = WhittakerBackend::reference;
      auto r = run_single(ys_[s], again);
      if (!r) return tl::unexpected(r.error());
      results_[s] = std::move(*r);
    }
    return std::move(results_);
  }

 private:
  enum class Rerun { no, alone, reference };
  struct Finishing {
    std::size_t lane;
    bool converged;
    Rerun rerun;
  };

  // Loads the next spectra into the idle lanes among g .. g + width - 1 (lanes left without a
  // spectrum get a harmless system); busy lanes keep their data.
  void load_group(std::size_t g) {
    const std::size_t width = k_.width;
    const double* src[16] = {};
    bool load[16] = {};
    for (std::size_t j = g; j < g + width; ++j) {
      Lane& lane = lane_[j];
      if (lane.spectrum >= 0) continue;
      load[j - g] = true;
      lane = Lane{};
      mean_[j] = 0;
      if (next_ >= ys_.size()) continue;
      lane.spectrum = static_cast<std::ptrdiff_t>(next_);
      lane.history.reserve(static_cast<std::size_t>(cfg_.it.max_iter) + 1);
      src[j - g] = ys_[next_].data();
      for (double v : ys_[next_]) lane.y_l1 += std::abs(v);
      ++active_;
      ++next_;
    }
    for (std::size_t r = 0; r < n_; ++r) {
      double* yr = y_ + r * lanes_ + g;
      double* wr = w_ + r * lanes_ + g;
      for (std::size_t j = 0; j < width; ++j) {
        if (!load[j]) continue;
        yr[j] = src[j] != nullptr ? src[j][r] : 0.0;
        wr[j] = 1.0;
      }
    }
  }

  void finish(std::size_t j, bool converged, Rerun rerun) {
    Lane& lane = lane_[j];
    const auto s = static_cast<std::size_t>(lane.spectrum);
    const bool unconverged = !converged && lane.solves == cfg_.it.max_iter + 1;
    if (rerun == Rerun::no && unconverged && cfg_.it.fidelity.replay_unconverged) rerun = Rerun::reference;
    --active_;
    lane.spectrum = -1;
    if (rerun != Rerun::no) {
      rerun_[s] = rerun;
    } else if (cfg_.it.fidelity.lapack_final_solve) {
      polish_.push(s, w_, j, lanes_, ys_[s], lane.solves, std::move(lane.history), converged, results_, cfg_.it.lam);
    } else {
      std::vector<double> z(n_);
      for (std::size_t r = 0; r < n_; ++r) z[r] = fz_[r * lanes_ + j];
      results_[s] = detail::make_result(std::move(z), lane.solves, std::move(lane.history), converged, cfg_.it.lam);
    }
  }

  // After the weights of this solve: record the measure, stop on tol or on max_iter + 1 solves.
  void record(std::size_t j, double measure) {
    Lane& lane = lane_[j];
    lane.history.push_back(measure);
    if (measure < cfg_.it.tol) {
      finishing_.push_back({j, true, Rerun::no});
    } else if (lane.solves == cfg_.it.max_iter + 1) {
      finishing_.push_back({j, false, Rerun::no});
    }
  }

  void step_asls() {
    k_.weights_asls(y_, fz_, w_, wn_, n_, lanes_, cfg_.p, d2_.data(), o2_.data());
    for (std::size_t j = 0; j < lanes_; ++j) {
      if (lane_[j].spectrum < 0) continue;
      ++lane_[j].solves;
      record(j, detail::relative_change(d2_[j], o2_[j]));
    }
  }

  void step_arpls() {
    // One shifted pass per lane (shift: the lane's last mean) for count, mean and sd.
    k_.neg_moments(y_, fz_, n_, lanes_, mean_.data(), cnt_.data(), sn_.data(), ss_.data(), sa_.data());
    for (std::size_t j = 0; j < lanes_; ++j) {
      off_[j] = 0;
      sc_[j] = 0;
      if (cnt_[j] < 2) continue;
      const double mean = mean_[j] + sn_[j] / cnt_[j];
      double sd = std::sqrt(std::max(0.0, (ss_[j] - sn_[j] * sn_[j] / cnt_[j]) / (cnt_[j] - 1)));
      if (sd == 0) sd = DBL_EPSILON;
      mean_[j] = mean;
      off_[j] = 2 * sd - mean;
      sc_[j] = 2 / sd;
    }
    k_.weights_logistic(y_, fz_, w_, wn_, n_, lanes_, off_.data(), sc_.data(), d2_.data(), o2_.data());
    for (std::size_t j = 0; j < lanes_; ++j) {
      if (lane_[j].spectrum < 0) continue;
      ++lane_[j].solves;
      if (cnt_[j] < 2) {
        finishing_.push_back({j, false, Rerun::no});
      } else {
        record(j, detail::relative_change(d2_[j], o2_[j]));
      }
    }
  }

  void step_airpls() {
    k_.neg_stats(y_, fz_, n_, lanes_, cnt_.data(), sn_.data(), sa_.data());
    for (std::size_t j = 0; j < lanes_; ++j) {
      sc_[j] = 0;
      Lane& lane = lane_[j];
      if (lane.spectrum < 0) continue;
      // A NaN solve needs the previous baseline, which this path does not keep: redo alone.
      if (!std::isfinite(sa_[j])) {
        finishing_.push_back({j, false, Rerun::alone});
        continue;
      }
      ++lane.solves;
      if (cnt_[j] < 2) {
        finishing_.push_back({j, false, Rerun::no});
        continue;
      }
      const double neg_l1 = std::abs(sn_[j]);
      const double measure = lane.y_l1 > 0 ? neg_l1 / lane.y_l1 : 0.0;
      lane.history.push_back(measure);
      if (measure < cfg_.it.tol || lane.solves == cfg_.it.max_iter + 1) {
        finishing_.push_back({j, measure < cfg_.it.tol, Rerun::no});
      } else {
        sc_[j] = std::min(lane.solves, 50) / neg_l1;
      }
    }
    k_.weights_airpls(y_, fz_, w_, wn_, n_, lanes_, sc_.data(), d2_.data(), o2_.data());
  }

  std::span<const std::span<const double>> ys_;
  Config cfg_;
  const LaneKernels& k_;
  std::size_t n_, lanes_;
  detail::SymBanded penalty_;
  detail::PenaltyRows pen_;
  std::vector<Lane> lane_;
  // y, w, w_next, l1, invd, fz (n x lanes each), then the polish queue's six: one allocation,
  // left uninitialised (every array is written before it is read).
  std::unique_ptr<double[]> arena_;
  double *y_ = nullptr, *w_ = nullptr, *wn_ = nullptr, *l1_ = nullptr, *invd_ = nullptr, *fz_ = nullptr;
  std::vector<double> cnt_, sn_, sa_, mean_, ss_, off_, sc_, d2_, o2_;
  std::vector<BaselineResult> results_;
  std::vector<Rerun> rerun_;
  std::vector<Finishing> finishing_;
  PolishQueue polish_;
  std::size_t next_ = 0;
  std::size_t active_ = 0;
};

Result<std::vector<BaselineResult>> run_batch(std::span<const std::span<const double>> ys, const Config& cfg) {
  if (ys.empty()) return std::vector<BaselineResult>{};
  if (auto ok = validate_batch(ys, cfg.it); !ok) return tl::unexpected(ok.error());
  const std::size_t n = ys.front().size();
  const LaneKernels* k = detail::resolve_kernels(cfg.it.backend);
  // Lanes hold whole spectra, which pays while the six lane arrays stay in L2. Beyond that
  // each spectrum runs alone: the partitioned solver's footprint is lanes times smaller.
  // (Doing only the final LAPACK-order solves across spectra in lanes was tried for long
  // spectra; streaming 16 spectra's factors made it no faster than the sequential solve.)
  const bool lanes_fit = n * k->batch_lanes * 6 * sizeof(double) <= (std::size_t{2} << 20);
  if (cfg.it.backend == WhittakerBackend::reference || cfg.it.diff_order != 2 || n < 64 || !lanes_fit) {
    std::vector<BaselineResult> out;
    out.reserve(ys.size());
    for (const auto& y : ys) {
      auto r = run_single(y, cfg);
      if (!r) return tl::unexpected(r.error());
      out.push_back(std::move(*r));
    }
    return out;
  }
  return LaneBatch(ys, cfg, *k).run();
}

}  // namespace

Result<std::vector<BaselineResult>> asls_batch(std::span<const std::span<const double>> ys, const AslsParams& params) {
  if (auto ok = detail::validate_open_unit(params.p, "p"); !ok) return tl::unexpected(ok.error());
  return run_batch(ys, {Kind::asls, static_cast<const IterationParams&>(params), params.p});
}

Result<std::vector<BaselineResult>> arpls_batch(std::span<const std::span<const double>> ys,
                                                const ArplsParams& params) {
  return run_batch(ys, {Kind::arpls, static_cast<const IterationParams&>(params), 0});
}

Result<std::vector<BaselineResult>> airpls_batch(std::span<const std::span<const double>> ys,
                                                 const AirplsParams& params) {
  return run_batch(ys, {Kind::airpls, static_cast<const IterationParams&>(params), 0});
}

}  // namespace ramanbench::spectra
