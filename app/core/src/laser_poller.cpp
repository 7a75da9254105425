// The laser's polling and command side (laser_poller.hpp).
#include "ramanbench/core/laser_poller.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace ramanbench::core {

using SteadyClock = std::chrono::steady_clock;

LaserPoller::LaserPoller(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock,
                         LaserWorkerOptions options)
    : laser_(std::move(laser)), options_(options), safety_(clock, options.lease) {
  snapshot_.publish(std::make_shared<LaserSnapshot>());
}

Result<void> LaserPoller::connect() {
  if (auto c = laser_->connect(); !c) return c;
  publish(laser_->status());
  safety_.renew_lease();
  next_poll_ = SteadyClock::now() + options_.poll_period;
  return {};
}

Result<void> LaserPoller::execute(LaserCommandKind kind, double value) {
  auto& l = *laser_;
  Result<void> r = fail(Errc::invalid_argument, "unknown laser command");
  switch (kind) {
    case LaserCommandKind::set_power_mw: r = l.set_power_mw(value); break;
    case LaserCommandKind::set_wavelength_nm: r = l.set_wavelength_nm(value); break;
    case LaserCommandKind::arm: r = l.arm(); break;
    case LaserCommandKind::enable_emission: r = safety_.request_emission(l); break;
    case LaserCommandKind::disable_emission: r = safety_.force_off(l, "requested"); break;
  }
  if (!r) {
    last_error_ = r.error().message;
    if (safety_.emission_requested()) (void)safety_.force_off(l, r.error().message);
  }
  return r;
}

std::chrono::milliseconds LaserPoller::step(bool force) {
  const auto now = SteadyClock::now();
  if (!force && now < next_poll_) return std::chrono::ceil<std::chrono::milliseconds>(next_poll_ - now);
  next_poll_ = std::min(std::max(next_poll_ + options_.poll_period, now), now + options_.poll_period);
  if (auto b = safety_.beat_if_due(*laser_); !b) (void)safety_.force_off(*laser_, b.error().message);
  auto st = laser_->status();
  (void)safety_.supervise(*laser_, st);
  publish(st);
  return options_.poll_period;
}

Result<instruments::LaserStatus> LaserPoller::shut_down() {
  if (!laser_->connected())
    return fail(Errc::device, last_error_.empty() ? "the link to the laser is lost" : last_error_);
  const auto off = safety_.force_off(*laser_, "worker stopped");
  auto st = laser_->status();
  laser_->disconnect();
  publish(st);
  if (!off) return tl::unexpected(off.error());
  if (!st) return tl::unexpected(st.error());
  if (st->state == instruments::LaserState::emitting || st->state == instruments::LaserState::warmup)
    return fail(Errc::safety,
                fmt::format("the laser still reports {} after the off command", instruments::to_string(st->state)));
  return *st;
}

void LaserPoller::publish(const Result<instruments::LaserStatus>& status) {
  auto s = std::make_shared<LaserSnapshot>();
  if (status)
    s->status = *status;
  else
    last_error_ = status.error().message;
  s->identity = laser_->identity();
  s->connected = laser_->connected();
  s->emission_requested = safety_.emission_requested();
  s->shutdown_reason = safety_.last_shutdown_reason();
  s->beats = static_cast<std::uint64_t>(safety_.beats());
  s->polls = ++polls_;
  s->last_error = last_error_;
  snapshot_.publish(std::move(s));
}

}  // namespace ramanbench::core
