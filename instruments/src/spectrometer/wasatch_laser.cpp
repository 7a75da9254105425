// The Wasatch built-in laser: power as PWM from the EEPROM calibration, enable with read-back
// and retries, interlock only where readable, watchdog changed only while the laser is off.
#include <cmath>

#include "spectrometer/wasatch_spectrometer_impl.hpp"

namespace ramanbench::instruments {

double WasatchLaser::max_power_mw() const { return owner_.eeprom().max_laser_mw; }

Result<void> WasatchLaser::set_power_mw(double mw) {
  const auto& e = owner_.eeprom();
  if (!(mw >= 0) || mw > e.max_laser_mw)
    return fail(Errc::invalid_argument,
                "laser power " + std::to_string(mw) + " mW outside 0.." + std::to_string(e.max_laser_mw) + " mW");
  const auto& c = e.laser_power_coeffs;
  const double percent = c[0] + mw * (c[1] + mw * (c[2] + mw * c[3]));
  if (mw == 0) {
    power_set_ = true;
    return set_enabled(false);
  }
  if (percent >= 100) {
    if (auto r = owner_.out(wasatch_op::modulation_enable, 0); !r) return r;  // 100 % = modulation off
  } else {
    // Wasatch.PY's "high resolution" PWM: a 1000 us period (0.1 % steps), the mode in which
    // every Wasatch laser power calibration is made.
    constexpr std::uint64_t period_us = 1000;
    const auto width = static_cast<std::uint64_t>(
        std::clamp(std::round(percent * static_cast<double>(period_us) / 100.0), 1.0, static_cast<double>(period_us)));
    auto send40 = [&](std::uint8_t op, std::uint64_t v) {
      return owner_.out_with_buffer(op, static_cast<std::uint16_t>(v & 0xFFFF),
                                    static_cast<std::uint16_t>((v >> 16) & 0xFFFF),
                                    static_cast<std::uint8_t>((v >> 32) & 0xFF));
    };
    if (auto r = send40(wasatch_op::modulation_period, period_us); !r) return r;
    if (auto r = send40(wasatch_op::modulation_width, width); !r) return r;
    if (auto r = owner_.out(wasatch_op::modulation_enable, 1); !r) return r;
  }
  power_set_ = true;
  return {};
}

Result<void> WasatchLaser::set_enabled(bool on) {
  if (on && !power_set_) return fail(Errc::safety, "laser power must be set before the laser is enabled");
  if (on) {
    auto il = interlock();
    if (!il) return tl::unexpected(il.error());
    if (*il == InterlockState::open) return fail(Errc::safety, "interlock open: the laser cannot fire");
  }
  // Series-XS: the read-back is not reliable (Wasatch.PY trusts the command there).
  if (owner_.series_xs()) {
    if (auto r = owner_.out(wasatch_op::laser_enable, on ? 1 : 0); !r) return r;
    commanded_ = on;
    return {};
  }
  // A unit that drops packets can miss a laser command: read back and retry.
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (auto r = owner_.out(wasatch_op::laser_enable, on ? 1 : 0); !r) return r;
    auto back = enabled();
    if (!back) return tl::unexpected(back.error());
    if (*back == on) return {};
  }
  return fail(Errc::device, std::string("laser did not read back as ") + (on ? "on" : "off") + " after 3 attempts");
}

Result<bool> WasatchLaser::enabled() {
  if (owner_.series_xs()) return commanded_;  // what was last commanded (see set_enabled)
  auto r = owner_.in(wasatch_op::get_laser_enabled, 0, 0, 1);
  if (!r) return tl::unexpected(r.error());
  if (r->size() != 1) return fail(Errc::device, "laser enabled read-back is not 1 byte");
  return (*r)[0] != 0;
}

Result<InterlockState> WasatchLaser::interlock() {
  if (!owner_.eeprom().has_interlock_feedback() && !owner_.model().arm) return InterlockState::not_readable;
  auto r = owner_.in(wasatch_op::can_laser_fire, 0, 0, 1);
  if (!r) return tl::unexpected(r.error());
  if (r->size() != 1) return fail(Errc::device, "interlock reply is not 1 byte");
  return (*r)[0] != 0 ? InterlockState::closed_may_fire : InterlockState::open;
}

Result<void> WasatchLaser::set_watchdog(std::chrono::seconds period) {
  if (period.count() <= 0 || period.count() > 0xFFFF)
    return fail(Errc::invalid_argument, "watchdog period must be 1..65535 s (0 would disable it)");
  auto on = enabled();
  if (!on) return tl::unexpected(on.error());
  if (*on) return fail(Errc::safety, "the watchdog is only changed while the laser is off");
  if (auto r =
          owner_.out(wasatch_op::second_tier, wasatch_op::set_watchdog, static_cast<std::uint16_t>(period.count()));
      !r)
    return r;
  auto back = owner_.in(wasatch_op::second_tier, wasatch_op::get_watchdog, 0, 2);
  if (!back) return tl::unexpected(back.error());
  if (back->size() != 2 || (((*back)[0] << 8) | (*back)[1]) != period.count())
    return fail(Errc::device, "watchdog period did not read back");
  return {};
}

}  // namespace ramanbench::instruments
