// The simulated RBL-1 laser (docs/protocols.md, "The RBL-1 register map"): register semantics, state machine, watchdog,
// interlock and simple physics (warm-up, power ramp, wavelength tuning, TEC dynamics). Time
// comes from the caller, so the same model runs on a manual clock in level-1 tests and on
// the steady clock inside the real Modbus server (`ramanbench sim laser`). Not thread-safe:
// its owner serialises access.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/laser_source.hpp"

namespace ramanbench::instruments {

struct LaserSimConfig {
  double max_power_mw = 500.0;
  double tune_min_nm = 770.0;
  double tune_max_nm = 800.0;
  double wavelength_nm = 785.0;
  std::chrono::milliseconds watchdog_timeout{2000};
  std::chrono::milliseconds warmup{2000};
  double power_ramp_mw_per_s = 2000.0;
  double tune_rate_nm_per_s = 10.0;
  double tec_setpoint_c = 25.0;
  std::chrono::milliseconds tec_time_constant{1500};
  double overtemp_limit_c = 45.0;
  std::uint16_t fw_version = 0x0100;  // 1.0
};

// Modbus exception codes the device answers with (0 = accepted).
namespace modbus_exception {
inline constexpr std::uint8_t none = 0;
inline constexpr std::uint8_t illegal_function = 1;
inline constexpr std::uint8_t illegal_address = 2;
inline constexpr std::uint8_t illegal_value = 3;
}  // namespace modbus_exception

class LaserSimDevice {
 public:
  static constexpr int k_coils = 3;
  static constexpr int k_holding = 7;
  static constexpr int k_input = 15;

  LaserSimDevice(LaserSimConfig config, Clock::TimePoint start);

  // Advances the model to `now` (in steps of at most 10 ms).
  void step(Clock::TimePoint now);

  std::uint8_t read_coils(int addr, int count, std::vector<bool>& out) const;
  std::uint8_t read_holding(int addr, int count, std::vector<std::uint16_t>& out) const;
  std::uint8_t read_input(int addr, int count, std::vector<std::uint16_t>& out) const;
  std::uint8_t write_coil(int addr, bool value, Clock::TimePoint now);
  // `fc06` = a single-register write (FC06), which may not touch half of a 32-bit register.
  std::uint8_t write_registers(int addr, std::span<const std::uint16_t> values, bool fc06, Clock::TimePoint now);

  // Fault injection and inputs.
  void set_interlock_closed(bool closed) { interlock_closed_ = closed; }
  void set_overtemp(bool on) { overtemp_forced_ = on; }
  void latch_fault(std::uint16_t bits);

  [[nodiscard]] LaserState state() const { return state_; }
  [[nodiscard]] bool emission_enable() const { return emission_enable_; }
  [[nodiscard]] std::uint16_t faults() const { return faults_; }
  [[nodiscard]] double actual_power_mw() const { return actual_power_mw_; }
  [[nodiscard]] double actual_wavelength_nm() const { return actual_wavelength_nm_; }
  [[nodiscard]] double tec_temp_c() const { return tec_temp_c_; }
  [[nodiscard]] std::uint16_t heartbeat() const { return hr_[5]; }
  [[nodiscard]] const LaserSimConfig& config() const { return config_; }

 private:
  void tick(Clock::TimePoint now, double dt_s);
  void update_state(Clock::TimePoint now);
  void enter_fault(std::uint16_t bits);
  void stop_emission();
  [[nodiscard]] bool preconditions_ok() const;
  [[nodiscard]] std::array<std::uint16_t, k_input> input_registers() const;

  LaserSimConfig config_;
  Clock::TimePoint last_step_;
  LaserState state_ = LaserState::off;
  bool emission_enable_ = false;
  bool shutter_requested_ = false;
  bool interlock_closed_ = true;
  bool overtemp_forced_ = false;
  std::uint16_t faults_ = 0;
  std::array<std::uint16_t, k_holding> hr_{};
  double actual_power_mw_ = 0.0;
  double actual_wavelength_nm_ = 0.0;
  double tec_temp_c_ = 25.0;
  double diode_temp_c_ = 25.0;
  Clock::TimePoint tec_in_window_since_;
  bool tec_in_window_ = true;
  Clock::TimePoint last_beat_;
  Clock::TimePoint warmup_started_;
  Clock::TimePoint deviation_since_;
  bool deviating_ = false;
};

}  // namespace ramanbench::instruments
