// The batch runner's laser (batch_laser.hpp).
#include "batch_laser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ramanbench/instruments/laser_factory.hpp"

namespace ramanbench::core::batch {

using namespace std::chrono_literals;
using instruments::LaserState;

std::string emission_fault(const LaserSnapshot& s) {
  std::string why = s.shutdown_reason.empty() ? s.last_error : s.shutdown_reason;
  if (s.status.fault_bits != 0) why += fmt::format(" (faults: {})", instruments::describe_faults(s.status.fault_bits));
  if (s.status.interlock_closed && !*s.status.interlock_closed && why.find("interlock") == std::string::npos)
    why += " (interlock open)";
  return why.empty() ? std::string(to_string(s.status.state)) : why;
}

BatchLaser::BatchLaser(const Plan& plan, const RunOptions& options, std::function<void(const std::string&)> log)
    : plan_(plan), opt_(options), log_(std::move(log)) {}

Result<void> BatchLaser::open() {
  instruments::LaserOpenOptions lo;
  lo.profile_dir = opt_.profile_dir;
  auto l = instruments::open_laser(plan_.instruments.laser_uri, lo);
  if (!l) return fail(l.error().code, fmt::format("laser '{}': {}", plan_.instruments.laser_uri, l.error().message));
  LaserWorkerOptions wo;
  // Each spectrum waits for a status read after its exposure, so the poll period bounds
  // the rate at short integration times.
  wo.poll_period = std::chrono::milliseconds(2);
  // The lease must outlive the longest gap between renewals: one spectrum's exposures plus
  // its processing and writing (renewed around each acquisition and at each progress step).
  double longest_ms = 0;
  for (const auto& s : plan_.samples)
    longest_ms = std::max(longest_ms, s.integration_ms.value_or(plan_.acquisition.integration_ms) *
                                          s.accumulations.value_or(plan_.acquisition.accumulations));
  longest_ms = std::max(longest_ms, plan_.acquisition.integration_ms * std::max(1, plan_.acquisition.dark_frames));
  wo.lease = std::chrono::milliseconds(2000 + static_cast<long long>(2 * longest_ms));
  worker_ = std::make_unique<LaserWorker>(std::move(*l), instruments::SteadyClock::instance(), wo);
  if (auto s = worker_->start(); !s)
    return fail(s.error().code, fmt::format("laser '{}': {}", plan_.instruments.laser_uri, s.error().message));
  session_ = std::make_unique<LaserSession>(*worker_, opt_.stop);
  return {};
}

instruments::LaserIlluminationFn BatchLaser::illumination() const {
  LaserWorker* w = worker_.get();
  return [w] {
    const auto s = w->snapshot();
    instruments::LaserIllumination ill;
    ill.emitting = s->status.state == LaserState::emitting;
    ill.power_mw = s->status.actual_power_mw.value_or(0);
    ill.wavelength_nm = s->status.actual_wavelength_nm.value_or(0);
    return ill;
  };
}

Result<void> BatchLaser::off() {
  if (!emitting_) return {};
  emitting_ = false;
  return session_->command(LaserCommandKind::disable_emission);
}

Result<void> BatchLaser::off_and_dark() {
  if (auto r = off(); !r) return fail(r.error().code, fmt::format("emission off for darks: {}", r.error().message));
  return session_->wait_for(
      [](const LaserSnapshot& s) {
        return s.status.state != LaserState::emitting && s.status.state != LaserState::warmup;
      },
      10s, "stop emitting");
}

std::string BatchLaser::shut_down(const Result<void>& off_result) {
  const auto seen = worker_->stop_verified();  // a status read after the off command
  if (off_result && seen) return "emission off (verified), disconnected";
  return "laser state UNKNOWN: the device stopped answering (" +
         (off_result ? seen.error().message : off_result.error().message) + "); check the laser";
}

Result<void> BatchLaser::check_emitting() const {
  const auto s = session_->snapshot();
  if (!s->emission_requested || s->status.state == LaserState::fault || !s->connected)
    return fail(Errc::safety, fmt::format("laser stopped emitting: {}", emission_fault(*s)));
  return {};
}

Result<void> BatchLaser::await_status_after(std::chrono::steady_clock::time_point t) {
  return session_->wait_for([&](const LaserSnapshot& sn) { return sn.status.read_at >= t || !sn.connected; }, 5s,
                            "report its status after the exposure");
}

Result<void> BatchLaser::settle(double wavelength_nm, double power_mw) {
  const auto& a = plan_.acquisition;
  auto ok = session_->wait_for(
      [&](const LaserSnapshot& s) {
        if (!s.emission_requested || s.status.state == LaserState::fault) return true;  // reported below
        if (s.status.state != LaserState::emitting) return false;
        const bool wl = !s.status.actual_wavelength_nm ||
                        std::abs(*s.status.actual_wavelength_nm - wavelength_nm) <= a.wavelength_tolerance_nm;
        const bool pw = !s.status.actual_power_mw ||
                        std::abs(*s.status.actual_power_mw - power_mw) <= a.power_tolerance_rel * power_mw + 1e-6;
        return wl && pw;
      },
      a.settle_timeout, fmt::format("settle at {:.3f} nm, {:.2f} mW", wavelength_nm, power_mw));
  if (!ok) return ok;
  return check_emitting();
}

Result<bool> BatchLaser::set(double wavelength_nm, double power_mw) {
  auto& laser = *session_;
  bool changed = false;
  if (std::abs(wavelength_nm - set_wavelength_nm_) > 1e-9) {
    if (auto r = laser.command(LaserCommandKind::set_wavelength_nm, wavelength_nm); !r)
      return fail(r.error().code, fmt::format("set wavelength {:.3f} nm: {}", wavelength_nm, r.error().message));
    // The meter's calibration factor follows the wavelength (optical profile).
    if (meter_ && meter_->profile() == instruments::PowerMeterProfile::optical)
      if (auto r = meter_->set_wavelength_nm(wavelength_nm); !r)
        return fail(r.error().code, fmt::format("power meter at {:.3f} nm: {}", wavelength_nm, r.error().message));
    set_wavelength_nm_ = wavelength_nm;
    changed = true;
  }
  if (std::abs(power_mw - set_power_mw_) > 1e-9) {
    if (auto r = laser.command(LaserCommandKind::set_power_mw, power_mw); !r)
      return fail(r.error().code, fmt::format("set power {:.3f} mW: {}", power_mw, r.error().message));
    set_power_mw_ = power_mw;
    changed = true;
  }
  if (!emitting_) {
    (void)laser.command(LaserCommandKind::arm);
    auto armed = laser.wait_for(
        [](const LaserSnapshot& s) {
          return s.status.state == LaserState::armed || s.status.state == LaserState::emitting ||
                 s.status.state == LaserState::warmup;
        },
        plan_.acquisition.settle_timeout, "arm");
    if (!armed) {
      const auto s = laser.snapshot();
      return fail(armed.error().code, fmt::format("{} (state {}: {})", armed.error().message,
                                                  to_string(s->status.state), emission_fault(*s)));
    }
    if (auto r = laser.command(LaserCommandKind::enable_emission); !r)
      return fail(r.error().code, fmt::format("emission on: {}", r.error().message));
    emitting_ = true;
    changed = true;
  }
  if (changed) {
    if (auto s = settle(set_wavelength_nm_, set_power_mw_); !s) return tl::unexpected(s.error());
  }
  if (!warmed_up_ && plan_.acquisition.laser_warmup.count() > 0) {
    log_(fmt::format("laser warm-up {} ms", plan_.acquisition.laser_warmup.count()));
    if (auto p = laser.pause(plan_.acquisition.laser_warmup); !p) return tl::unexpected(p.error());
    if (auto c = check_emitting(); !c) return tl::unexpected(c.error());
  }
  warmed_up_ = true;
  return changed;
}

Result<void> BatchLaser::regulate(double target, double wavelength_nm, const std::function<Result<double>()>& meter) {
  const double max_mw = snapshot()->identity.max_power_mw;
  for (int i = 0; i < opt_.regulation_max_steps; ++i) {
    auto m = meter();
    if (!m) return fail(m.error().code, fmt::format("power meter: {}", m.error().message));
    if (std::abs(*m - target) <= opt_.regulation_tolerance_rel * target) return {};
    if (!(*m > 0))
      return fail(Errc::device, fmt::format("power meter reads {} mW at a {:.3f} mW set-point: no light at the sample",
                                            *m, set_power_mw_));
    double next = set_power_mw_ * target / *m;
    if (max_mw > 0) next = std::min(next, max_mw);
    if (std::abs(next - set_power_mw_) < 1e-6)
      return fail(Errc::device,
                  fmt::format("cannot reach {:.3f} mW at the sample: {:.3f} mW at the laser's maximum {:.1f} mW",
                              target, *m, max_mw));
    if (auto r = set(wavelength_nm, next); !r) return tl::unexpected(r.error());
  }
  auto m = meter();
  if (m && std::abs(*m - target) <= opt_.regulation_tolerance_rel * target) return {};
  return fail(Errc::numerical,
              fmt::format("power at the sample did not reach {:.3f} mW within {} steps (last {:.3f} mW)", target,
                          opt_.regulation_max_steps, m ? *m : 0.0));
}

}  // namespace ramanbench::core::batch
