// The calibration run behind the Calibration panel: read, SIL, cascade, report, traces.
#include "ramanbench/core/bench/calibration_service.hpp"

#include <fmt/core.h>

#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/report.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/calibration/trajectory.hpp"

namespace ramanbench::core::bench {
namespace {

namespace cal = calibration;

// The unit a parameter's file name carries (k_parameter_names end in their unit).
std::string unit_of(std::string_view name) {
  static constexpr std::pair<std::string_view, std::string_view> suffixes[] = {
      {"_per_m", "1/m"}, {"_rad_s", "rad/s"}, {"_mps2", "m/s^2"}, {"_mps", "m/s"},
      {"_hz", "Hz"},     {"_rad", "rad"},     {"_m", "m"}};
  for (const auto& [suffix, unit] : suffixes)
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix) return std::string(unit);
  return "";
}

// Every parameter's estimate and sigma after each shot, thinned to at most `max_points`
// (always keeping the last shot, where the plots end).
std::vector<ParameterTrace> traces(const cal::CascadeResult& r, const cal::CalibrationReport& rep,
                                   std::size_t max_points) {
  std::vector<ParameterTrace> out;
  const std::size_t n = std::min(r.value.size(), r.shots.size());
  if (n == 0) return out;
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  const double t0 = r.shots.front().t_s;
  for (std::size_t p = 0; p < cal::k_parameter_names.size(); ++p) {
    ParameterTrace t;
    t.name = std::string(cal::k_parameter_names[p]);
    t.unit = unit_of(t.name);
    for (std::size_t k = 0; k < n; k += stride) {
      const std::size_t i = (k + stride >= n) ? n - 1 : k;
      t.t_s.push_back(r.shots[i].t_s - t0);
      t.estimate.push_back(r.value[i][p]);
      t.sigma.push_back(r.sigma[i][p]);
    }
    for (const auto& pr : rep.parameters)
      if (pr.name == t.name) t.truth = pr.truth;
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

CalibrationService::~CalibrationService() { cancel(); }  // run_'s destructor joins

void CalibrationService::cancel() {
  std::lock_guard lock(mutex_);
  if (run_.joinable()) run_.request_stop();  // the run publishes "cancelled" at its next stage
}

void CalibrationService::start(const std::string& trajectory_path, const std::string& scenario_path) {
  std::lock_guard lock(mutex_);
  // One run at a time. This waits for a previous run; it is called from the bench's control
  // thread, never from the frame loop.
  if (run_.joinable()) {
    run_.request_stop();
    run_.join();
  }
  board_.update([&](StatusSnapshot& st) {
    st.calibration = {};
    st.calibration.running = true;
    st.calibration.stage = "reading " + scenario_path;
    board_.append_log(st, LogLevel::info, "calibration run started: " + trajectory_path + " + " + scenario_path);
  });
  run_ = std::jthread([this, trajectory_path, scenario_path](std::stop_token stop) {
    auto stage = [&](double progress, std::string text) {
      board_.update([&](StatusSnapshot& st) {
        st.calibration.progress = progress;
        st.calibration.stage = std::move(text);
      });
    };
    auto finish_error = [&](const std::string& text) {
      board_.update([&](StatusSnapshot& st) {
        st.calibration.running = false;
        st.calibration.error = text;
        st.calibration.stage = "failed";
        board_.append_log(st, LogLevel::error, "calibration: " + text);
      });
    };
    auto cancelled = [&] {
      if (!stop.stop_requested()) return false;
      board_.update([&](StatusSnapshot& st) {
        st.calibration.running = false;
        st.calibration.stage = "cancelled";
        board_.append_log(st, LogLevel::info, "calibration run cancelled");
      });
      return true;
    };

    auto sc = cal::read_scenario(scenario_path);
    if (!sc) return finish_error(sc.error().message);
    if (!sc->truth) return finish_error(scenario_path + ": needs a [truth] table to simulate the shots (SIL)");
    stage(0.05, "reading " + trajectory_path);
    auto traj = cal::read_trajectory_csv(trajectory_path);
    if (!traj) return finish_error(traj.error().message);
    if (cancelled()) return;
    stage(0.15, fmt::format("SIL: simulating shots ({} s of trajectory)",
                            traj->t_s.empty() ? 0.0 : traj->t_s.back() - traj->t_s.front()));
    auto m = cal::simulate_measurements(*traj, *sc);
    if (!m) return finish_error(m.error().message);
    if (cancelled()) return;
    stage(0.4, fmt::format("cascaded EKF over {} shots", m->shots.size()));
    const cal::CascadeResult result = cal::run_cascade(*m, *sc);
    if (cancelled()) return;  // the cascade has no cancellation point: its result is dropped
    stage(0.95, "report");
    const cal::CalibrationReport rep = cal::make_report(result, *m, *sc);
    auto tr = traces(result, rep, k_max_trace_points);
    board_.update([&](StatusSnapshot& st) {
      auto& c = st.calibration;
      c.running = false;
      c.progress = 1;
      c.stage = fmt::format("done: {} ({} shots, {} gated, {} ambiguous)", cal::to_string(rep.status), rep.shots,
                            rep.gated, rep.ambiguous);
      c.parameters = std::move(tr);
      c.lambda_opt_nm = rep.lambda_opt_nm.value;
      c.lambda_sigma_nm = rep.lambda_opt_nm.sigma;
      const bool usable =
          rep.status == cal::CascadeStatus::converged || rep.status == cal::CascadeStatus::not_converged;
      c.plausible = rep.plausibility.plausible && usable;
      c.verdict = c.plausible
                      ? (rep.plausibility.reason.empty() ? "plausible" : rep.plausibility.reason)
                      : "NOT plausible: " + (rep.plausibility.reason.empty() ? rep.reason : rep.plausibility.reason);
      if (!rep.reason.empty() && rep.status != cal::CascadeStatus::converged) c.error = rep.reason;
      board_.append_log(st, c.plausible ? LogLevel::info : LogLevel::warning,
                        fmt::format("calibration: lambda_opt = {:.6f} +- {:.2g} nm ({})", rep.lambda_opt_nm.value,
                                    rep.lambda_opt_nm.sigma, c.verdict));
    });
  });
}

}  // namespace ramanbench::core::bench
