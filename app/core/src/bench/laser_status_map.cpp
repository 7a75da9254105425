// instruments::LaserStatus -> core::LaserStatus, field by field.
#include "ramanbench/core/bench/laser_status_map.hpp"

namespace ramanbench::core::bench {

LaserState to_ui(instruments::LaserState s) {
  switch (s) {
    case instruments::LaserState::off: return LaserState::off;
    case instruments::LaserState::armed: return LaserState::armed;
    case instruments::LaserState::warmup: return LaserState::warmup;
    case instruments::LaserState::emitting: return LaserState::emitting;
    case instruments::LaserState::fault: return LaserState::fault;
    case instruments::LaserState::unknown: return LaserState::unknown;
  }
  return LaserState::unknown;
}

LaserStatus to_ui_status(const LaserSnapshot& snap, bool operator_armed, double power_setpoint_mw,
                         double wavelength_setpoint_nm) {
  const auto& st = snap.status;
  const auto& id = snap.identity;
  LaserStatus l;
  l.connection = snap.connected ? Connection::connected : Connection::disconnected;
  l.model = id.model;
  l.state = snap.connected ? to_ui(st.state) : LaserState::unknown;
  if (!st.interlock_closed)
    l.interlock = InterlockState::not_readable;
  else
    l.interlock = *st.interlock_closed ? InterlockState::closed : InterlockState::open;
  l.operator_armed = operator_armed;
  l.enable_pending = snap.emission_requested && st.state != instruments::LaserState::emitting;
  l.fault_bits = st.fault_bits;
  l.fault_text = st.fault_bits != 0 ? instruments::describe_faults(st.fault_bits) : std::string{};
  l.power_setpoint_mw = power_setpoint_mw;
  l.actual_power_mw = st.actual_power_mw.value_or(0.0);
  l.max_power_mw = id.max_power_mw;
  l.wavelength_setpoint_nm = wavelength_setpoint_nm;
  l.actual_wavelength_nm = st.actual_wavelength_nm.value_or(wavelength_setpoint_nm);
  l.min_wavelength_nm = id.tune_min_nm;
  l.max_wavelength_nm = id.tune_max_nm;
  l.diode_temperature_c = st.diode_temp_c.value_or(0.0);
  l.tec_temperature_c = st.tec_temp_c.value_or(0.0);
  l.has_watchdog = id.has_watchdog;
  return l;
}

}  // namespace ramanbench::core::bench
