// Setpoint regulation to a target power at the sample (proportional first step, then secant).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "power/power_meter_regulate.hpp"

namespace ramanbench::instruments {
namespace {

std::string mw(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g mW", v);
  return b;
}

}  // namespace

Result<PowerRegulationResult> regulate_power_at_sample(const std::function<Result<void>(double)>& set_setpoint_mw,
                                                       const std::function<Result<double>()>& read_power_mw,
                                                       double initial_setpoint_mw, const PowerRegulationOptions& o) {
  if (!(o.target_mw > 0) || !(o.max_setpoint_mw > 0) || !(o.tolerance_fraction > 0) || o.max_steps < 1 ||
      o.readings_per_step < 1)
    return fail(Errc::invalid_argument,
                "power regulation: target_mw, max_setpoint_mw and tolerance must be > 0, "
                "max_steps and readings_per_step >= 1");
  PowerRegulationResult out;
  double setpoint = std::clamp(initial_setpoint_mw, 0.0, o.max_setpoint_mw);
  for (int step = 0; step <= o.max_steps; ++step) {
    if (auto r = set_setpoint_mw(setpoint); !r) return tl::unexpected(r.error());
    double sum = 0;
    for (int i = 0; i < o.readings_per_step; ++i) {
      auto p = read_power_mw();
      if (!p) return tl::unexpected(p.error());
      sum += *p;
    }
    const double measured = sum / o.readings_per_step;
    out.steps.push_back({setpoint, measured});
    out.setpoint_mw = setpoint;
    out.measured_mw = measured;
    if (std::abs(measured - o.target_mw) <= o.tolerance_fraction * o.target_mw) return out;
    if (step == o.max_steps) break;
    if (measured < o.min_measurable_mw)
      return fail(Errc::device, "power regulation: the power meter reads " + mw(measured) + " at setpoint " +
                                    mw(setpoint) + ": is the laser emitting onto the sensor?");
    double next = setpoint * o.target_mw / measured;
    if (out.steps.size() >= 2) {
      const auto& a = out.steps[out.steps.size() - 2];
      const auto& b = out.steps.back();
      const double slope = (b.measured_mw - a.measured_mw) / (b.setpoint_mw - a.setpoint_mw);
      if (std::isfinite(slope) && slope > 0) next = b.setpoint_mw + (o.target_mw - b.measured_mw) / slope;
    }
    if (next > o.max_setpoint_mw) {
      if (setpoint >= o.max_setpoint_mw)
        return fail(Errc::invalid_argument, "power regulation: " + mw(o.target_mw) +
                                                " at the sample needs more than the "
                                                "laser's " +
                                                mw(o.max_setpoint_mw) + " (reads " + mw(measured) + " there)");
      next = o.max_setpoint_mw;
    }
    setpoint = std::max(next, 0.0);
  }
  return fail(Errc::numerical, "power regulation: " + std::to_string(o.max_steps) + " steps did not reach " +
                                   mw(o.target_mw) + " within " + std::to_string(o.tolerance_fraction * 100) +
                                   " % (last: " + mw(out.measured_mw) + " at setpoint " + mw(out.setpoint_mw) + ")");
}

}  // namespace ramanbench::instruments
