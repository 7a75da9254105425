// The RBL-1 laser model: registers, state machine (docs/protocols.md, "RBL-1 state machine"), watchdog and physics.
#include "ramanbench/instruments/laser_sim_device.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::instruments {
namespace {

using std::chrono::milliseconds;
namespace ex = modbus_exception;

std::uint16_t tenths(double v) { return static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(v * 10.0))); }
std::uint32_t picometres(double nm) { return static_cast<std::uint32_t>(std::llround(nm * 1000.0)); }
double approach(double from, double to, double max_step) {
  return from < to ? std::min(to, from + max_step) : std::max(to, from - max_step);
}

}  // namespace

LaserSimDevice::LaserSimDevice(LaserSimConfig config, Clock::TimePoint start)
    : config_(config), last_step_(start), tec_in_window_since_(start - std::chrono::seconds(10)), last_beat_(start) {
  hr_[0] = 0;
  const std::uint32_t wl = picometres(config_.wavelength_nm);
  hr_[1] = static_cast<std::uint16_t>(wl >> 16);
  hr_[2] = static_cast<std::uint16_t>(wl & 0xFFFF);
  hr_[3] = tenths(config_.tec_setpoint_c);
  hr_[4] = static_cast<std::uint16_t>(config_.watchdog_timeout.count());
  hr_[6] = static_cast<std::uint16_t>(config_.warmup.count());
  actual_wavelength_nm_ = config_.wavelength_nm;
  tec_temp_c_ = config_.tec_setpoint_c;
  diode_temp_c_ = config_.tec_setpoint_c;
  update_state(start);
}

void LaserSimDevice::step(Clock::TimePoint now) {
  constexpr auto k_max_dt = milliseconds(10);
  while (last_step_ < now) {
    const auto dt = std::min<Clock::Duration>(k_max_dt, now - last_step_);
    last_step_ += dt;
    tick(last_step_, std::chrono::duration<double>(dt).count());
  }
}

void LaserSimDevice::tick(Clock::TimePoint now, double dt_s) {
  const double tec_set_c = static_cast<std::int16_t>(hr_[3]) / 10.0;
  const double tau_s = std::chrono::duration<double>(config_.tec_time_constant).count();
  tec_temp_c_ += (tec_set_c - tec_temp_c_) * std::min(1.0, dt_s / tau_s);
  const bool in_window = std::fabs(tec_temp_c_ - tec_set_c) <= 0.5;
  if (in_window && !tec_in_window_) tec_in_window_since_ = now;
  tec_in_window_ = in_window;
  // The diode runs a little above the TEC with current; forced over-temperature heats it fast.
  const double diode_target_c = overtemp_forced_ ? 70.0 : tec_temp_c_ + actual_power_mw_ * 0.004;
  diode_temp_c_ += (diode_target_c - diode_temp_c_) * std::min(1.0, dt_s / 0.3);

  const bool current_on = state_ == LaserState::warmup || state_ == LaserState::emitting;
  const double target_mw = current_on ? hr_[0] / 10.0 : 0.0;
  actual_power_mw_ = approach(actual_power_mw_, target_mw, config_.power_ramp_mw_per_s * dt_s);
  const double wl_set_nm = ((static_cast<std::uint32_t>(hr_[1]) << 16) | hr_[2]) / 1000.0;
  actual_wavelength_nm_ = approach(actual_wavelength_nm_, wl_set_nm, config_.tune_rate_nm_per_s * dt_s);
  update_state(now);
}

bool LaserSimDevice::preconditions_ok() const {
  const bool tec_stable = tec_in_window_ && last_step_ - tec_in_window_since_ >= std::chrono::seconds(2);
  return interlock_closed_ && faults_ == 0 && tec_stable;
}

void LaserSimDevice::stop_emission() {
  emission_enable_ = false;
  actual_power_mw_ = 0.0;  // diode current off within one control cycle
}

void LaserSimDevice::enter_fault(std::uint16_t bits) {
  faults_ |= bits;
  stop_emission();
  shutter_requested_ = false;
  state_ = LaserState::fault;
}

void LaserSimDevice::latch_fault(std::uint16_t bits) { enter_fault(bits); }

void LaserSimDevice::update_state(Clock::TimePoint now) {
  if (diode_temp_c_ > config_.overtemp_limit_c) enter_fault(laser_fault::diode_overtemp);
  const bool current_on = state_ == LaserState::warmup || state_ == LaserState::emitting;
  if (current_on) {
    if (!interlock_closed_) return enter_fault(laser_fault::interlock);
    if (now - last_beat_ >= milliseconds(hr_[4])) return enter_fault(laser_fault::watchdog);
    if (!tec_in_window_ && now - tec_in_window_since_ > std::chrono::seconds(10)) return enter_fault(laser_fault::tec);
  }
  const double set_mw = hr_[0] / 10.0;
  switch (state_) {
    case LaserState::off:
    case LaserState::unknown: state_ = preconditions_ok() ? LaserState::armed : LaserState::off; break;
    case LaserState::armed:
      if (!preconditions_ok()) state_ = LaserState::off;
      break;
    case LaserState::warmup:
      if (now - warmup_started_ >= milliseconds(hr_[6]) && std::fabs(actual_power_mw_ - set_mw) <= 0.05 * set_mw) {
        state_ = LaserState::emitting;
        deviating_ = false;
      }
      break;
    case LaserState::emitting: {
      const bool off = std::fabs(actual_power_mw_ - set_mw) > 0.1 * set_mw;
      if (off && !deviating_) deviation_since_ = now;
      deviating_ = off;
      if (off && now - deviation_since_ > std::chrono::seconds(1)) enter_fault(laser_fault::power_deviation);
      break;
    }
    case LaserState::fault: break;
  }
}

std::array<std::uint16_t, LaserSimDevice::k_input> LaserSimDevice::input_registers() const {
  std::array<std::uint16_t, k_input> ir{};
  ir[0] = static_cast<std::uint16_t>(state_ == LaserState::unknown ? LaserState::off : state_);
  ir[1] = static_cast<std::uint16_t>(std::lround(actual_power_mw_ * 10.0));
  const std::uint32_t wl = picometres(actual_wavelength_nm_);
  ir[2] = static_cast<std::uint16_t>(wl >> 16);
  ir[3] = static_cast<std::uint16_t>(wl & 0xFFFF);
  ir[4] = tenths(diode_temp_c_);
  ir[5] = tenths(tec_temp_c_);
  const bool current_on = state_ == LaserState::warmup || state_ == LaserState::emitting;
  const bool tec_stable = tec_in_window_ && last_step_ - tec_in_window_since_ >= std::chrono::seconds(2);
  ir[6] = static_cast<std::uint16_t>((interlock_closed_ ? 1 : 0) |
                                     (shutter_requested_ && state_ != LaserState::fault ? 2 : 0) |
                                     (current_on ? 4 : 0) | (tec_stable ? 8 : 0));
  ir[7] = faults_;
  ir[8] = config_.fw_version;
  ir[9] = 1;
  ir[10] = static_cast<std::uint16_t>(std::lround(config_.max_power_mw * 10.0));
  const std::uint32_t lo = picometres(config_.tune_min_nm);
  const std::uint32_t hi = picometres(config_.tune_max_nm);
  ir[11] = static_cast<std::uint16_t>(lo >> 16);
  ir[12] = static_cast<std::uint16_t>(lo & 0xFFFF);
  ir[13] = static_cast<std::uint16_t>(hi >> 16);
  ir[14] = static_cast<std::uint16_t>(hi & 0xFFFF);
  return ir;
}

std::uint8_t LaserSimDevice::read_coils(int addr, int count, std::vector<bool>& out) const {
  if (addr < 0 || count < 1 || addr + count > k_coils) return ex::illegal_address;
  const bool coils[k_coils] = {emission_enable_, shutter_requested_ && state_ != LaserState::fault, false};
  out.assign(coils + addr, coils + addr + count);
  return ex::none;
}

std::uint8_t LaserSimDevice::read_holding(int addr, int count, std::vector<std::uint16_t>& out) const {
  if (addr < 0 || count < 1 || addr + count > k_holding) return ex::illegal_address;
  out.assign(hr_.begin() + addr, hr_.begin() + addr + count);
  return ex::none;
}

std::uint8_t LaserSimDevice::read_input(int addr, int count, std::vector<std::uint16_t>& out) const {
  if (addr < 0 || count < 1 || addr + count > k_input) return ex::illegal_address;
  const auto ir = input_registers();
  out.assign(ir.begin() + addr, ir.begin() + addr + count);
  return ex::none;
}

std::uint8_t LaserSimDevice::write_coil(int addr, bool value, Clock::TimePoint now) {
  step(now);
  switch (addr) {
    case 0:
      if (!value) {
        const bool was_on = state_ == LaserState::warmup || state_ == LaserState::emitting;
        stop_emission();
        if (was_on) state_ = preconditions_ok() ? LaserState::armed : LaserState::off;
        return ex::none;
      }
      if (state_ == LaserState::warmup || state_ == LaserState::emitting) {
        last_beat_ = now;  // a repeated enable counts as a beat
        return ex::none;
      }
      if (state_ != LaserState::armed || hr_[0] == 0) return ex::illegal_value;
      emission_enable_ = true;
      state_ = LaserState::warmup;
      warmup_started_ = now;
      last_beat_ = now;
      return ex::none;
    case 1: shutter_requested_ = value; return ex::none;
    case 2:
      if (value) {
        std::uint16_t persisting = 0;
        if (diode_temp_c_ > config_.overtemp_limit_c) persisting |= laser_fault::diode_overtemp;
        if (!interlock_closed_) persisting |= faults_ & laser_fault::interlock;
        faults_ = persisting;
        if (state_ == LaserState::fault && faults_ == 0) state_ = LaserState::off;
        update_state(now);
      }
      return ex::none;
    default: return ex::illegal_address;
  }
}

std::uint8_t LaserSimDevice::write_registers(int addr, std::span<const std::uint16_t> values, bool fc06,
                                             Clock::TimePoint now) {
  step(now);
  const int count = static_cast<int>(values.size());
  if (addr < 0 || count < 1 || addr + count > k_holding) return ex::illegal_address;
  // The 32-bit wavelength (HR1-2) must be written whole, by one FC16.
  const bool touches_1 = addr <= 1 && addr + count > 1;
  const bool touches_2 = addr <= 2 && addr + count > 2;
  if ((touches_1 || touches_2) && (fc06 || touches_1 != touches_2)) return ex::illegal_value;
  auto next = hr_;
  std::copy(values.begin(), values.end(), next.begin() + addr);
  auto in = [&](int r) { return addr <= r && r < addr + count; };
  const bool emitting = state_ == LaserState::warmup || state_ == LaserState::emitting;
  if (in(0) && next[0] > std::lround(config_.max_power_mw * 10.0)) return ex::illegal_value;
  if (touches_1) {
    const double nm = ((static_cast<std::uint32_t>(next[1]) << 16) | next[2]) / 1000.0;
    if (nm < config_.tune_min_nm - 1e-9 || nm > config_.tune_max_nm + 1e-9) return ex::illegal_value;
  }
  if (in(3)) {
    const auto t = static_cast<std::int16_t>(next[3]);
    if (t < 150 || t > 350) return ex::illegal_value;
  }
  if (in(4) && (next[4] < 200 || next[4] > 10000 || emitting)) return ex::illegal_value;
  if (in(6) && next[6] > 60000) return ex::illegal_value;
  if (in(5) && next[5] != hr_[5]) last_beat_ = now;
  hr_ = next;
  update_state(now);
  return ex::none;
}

}  // namespace ramanbench::instruments
