// The app core's laser-safety policy.
#include "ramanbench/core/laser_safety.hpp"

#include <fmt/core.h>

namespace ramanbench::core {

using instruments::LaserState;

SafetyVerdict may_emit(const instruments::LaserStatus& s, bool interlock_required) {
  if (s.fault_bits != 0) return {false, fmt::format("fault latched ({})", instruments::describe_faults(s.fault_bits))};
  if (!s.interlock_closed && interlock_required) return {false, "interlock not readable"};
  if (s.interlock_closed && !*s.interlock_closed) return {false, "interlock open"};
  if (s.state != LaserState::armed && s.state != LaserState::warmup && s.state != LaserState::emitting)
    return {false, fmt::format("laser is {}, not ARMED", instruments::to_string(s.state))};
  return {true, ""};
}

LaserSafety::LaserSafety(instruments::Clock& clock, std::chrono::milliseconds lease)
    : clock_(clock), lease_(lease), lease_renewed_(clock.now()) {}

void LaserSafety::renew_lease() { lease_renewed_ = clock_.now(); }

bool LaserSafety::lease_valid() const { return clock_.now() - lease_renewed_ < lease_; }

Result<void> LaserSafety::request_emission(instruments::LaserSource& laser) {
  auto st = laser.status();
  if (!st) {
    (void)force_off(laser, st.error().message);
    return tl::unexpected(st.error());
  }
  const auto v = may_emit(*st, laser.identity().has_interlock);
  if (!v.allowed) return fail(Errc::safety, fmt::format("{}: emission refused: {}", laser.name(), v.reason));
  if (!lease_valid())
    return fail(Errc::safety, fmt::format("{}: emission refused: application lease expired", laser.name()));
  emission_requested_ = true;
  if (auto e = laser.enable_emission(); !e) {
    (void)force_off(laser, e.error().message);
    return e;
  }
  last_beat_ = clock_.now();
  return {};
}

Result<void> LaserSafety::force_off(instruments::LaserSource& laser, const std::string& why) {
  emission_requested_ = false;
  last_shutdown_reason_ = why;
  if (!laser.connected()) return {};
  return laser.disable_emission();
}

Result<void> LaserSafety::beat_if_due(instruments::LaserSource& laser) {
  if (!emission_requested_ || !lease_valid()) return {};
  const auto timeout = laser.watchdog_timeout();
  if (timeout.count() <= 0) return {};  // no device watchdog: nothing to beat
  if (clock_.now() - last_beat_ < timeout / 4) return {};
  last_beat_ = clock_.now();
  beats_++;
  return laser.heartbeat();
}

Result<void> LaserSafety::supervise(instruments::LaserSource& laser, const Result<instruments::LaserStatus>& status) {
  if (!emission_requested_) return {};
  if (!status) return force_off(laser, status.error().message);
  if (!lease_valid()) return force_off(laser, "application lease expired");
  const auto v = may_emit(*status, laser.identity().has_interlock);
  if (!v.allowed) return force_off(laser, v.reason);
  return {};
}

}  // namespace ramanbench::core
