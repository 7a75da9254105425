// The RBL-1 profile built in, so the project's own map works without the assets folder;
// a unit test checks it is byte-identical to assets/devices/ramanbench-laser.toml.
#include "ramanbench/instruments/profile_device.hpp"

namespace ramanbench::instruments {

std::string_view builtin_rbl1_profile_text() {
  static constexpr std::string_view k_text = R"RBL1(
# RamanBench Modbus laser register map RBL-1 (docs/protocols.md, "The RBL-1 register map"), as a device profile.
# Addresses are zero-based PDU addresses; 32-bit values are two registers, high word first.
# fc: 1/5 coils, 3/6/16 holding registers (6 or 16 is the write function), 4 input registers.

[device]
name = "RamanBench RBL-1 laser"
transport = "any"
unit_id = 1
min_poll_ms = 0
word_order = "high_first"
watchdog = "register"
map_version = 1

[signal.emission_enable]
fc = 5
addr = 0

[signal.shutter]
fc = 5
addr = 1

[signal.clear_fault]
fc = 5
addr = 2

[signal.power_setpoint]
fc = 6
addr = 0
type = "u16"
scale = 0.1
unit = "mW"

[signal.wavelength_setpoint]
fc = 16
addr = 1
type = "u32"
scale = 0.001
unit = "nm"

[signal.tec_setpoint]
fc = 6
addr = 3
type = "i16"
scale = 0.1
unit = "C"

[signal.watchdog_timeout]
fc = 6
addr = 4
unit = "ms"

[signal.heartbeat]
fc = 6
addr = 5

[signal.warmup]
fc = 6
addr = 6
unit = "ms"

[signal.state]
fc = 4
addr = 0
enum = { 0 = "OFF", 1 = "ARMED", 2 = "WARMUP", 3 = "EMITTING", 4 = "FAULT" }

[signal.actual_power]
fc = 4
addr = 1
scale = 0.1
unit = "mW"

[signal.actual_wavelength]
fc = 4
addr = 2
type = "u32"
scale = 0.001
unit = "nm"

[signal.diode_temp]
fc = 4
addr = 4
type = "i16"
scale = 0.1
unit = "C"

[signal.tec_temp]
fc = 4
addr = 5
type = "i16"
scale = 0.1
unit = "C"

[signal.interlock_closed]
fc = 4
addr = 6
bit = 0

[signal.shutter_open]
fc = 4
addr = 6
bit = 1

[signal.diode_current_on]
fc = 4
addr = 6
bit = 2

[signal.tec_stable]
fc = 4
addr = 6
bit = 3

[signal.faults]
fc = 4
addr = 7

[signal.fw_version]
fc = 4
addr = 8

[signal.map_version]
fc = 4
addr = 9

[signal.max_power]
fc = 4
addr = 10
scale = 0.1
unit = "mW"

[signal.tune_min]
fc = 4
addr = 11
type = "u32"
scale = 0.001
unit = "nm"

[signal.tune_max]
fc = 4
addr = 13
type = "u32"
scale = 0.001
unit = "nm"
)RBL1";
  return k_text.substr(1);  // the raw string starts with a newline
}

}  // namespace ramanbench::instruments
