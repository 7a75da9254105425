// Device profiles (docs/protocols.md, "Device profiles"): a TOML file maps each logical laser signal to a
// register type, address, scale, signedness, word order and enum, so one Modbus driver
// serves RBL-1 and real lasers. Loading is strict: unknown keys, overlapping registers and
// impossible scales are errors naming the file, line and key.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/instruments/laser_source.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

enum class RegisterKind : std::uint8_t { coil, discrete_input, holding, input };
enum class ValueType : std::uint8_t { boolean, u16, i16, u32, i32 };
std::string_view to_string(RegisterKind k);  // "coil", "HR", "IR", "DI"

struct SignalMap {
  std::string name;  // logical name: "state", "power_setpoint", ...
  RegisterKind kind = RegisterKind::holding;
  int fc = 3;    // as written in the profile (write function for coils and holding registers)
  int addr = 0;  // zero-based PDU address
  ValueType type = ValueType::u16;
  bool high_word_first = true;                        // 32-bit values
  double scale = 1.0;                                 // physical = raw * scale
  std::string unit;                                   // "mW", "nm", "C", "ms", "percent", "" (counts, enums, bits)
  std::optional<int> bit;                             // a boolean taken from one bit of a register
  std::optional<int> equals;                          // a boolean that is true when the register equals this value
  std::map<int, LaserState> states;                   // `enum` of the state signal
  std::map<std::uint16_t, std::uint16_t> fault_bits;  // device mask -> laser_fault bits (empty: RBL-1 bits as is)
  std::map<int, std::uint16_t> fault_enum;            // device fault code -> laser_fault bits (`fault_enum`)

  [[nodiscard]] int words() const { return type == ValueType::u32 || type == ValueType::i32 ? 2 : 1; }
  [[nodiscard]] std::string where() const;  // "IR 7 (faults)"
};

struct DeviceProfile {
  std::string id;         // file stem: "ramanbench-laser"
  std::string name;       // [device] name
  std::string source;     // file it came from, for messages
  std::string transport;  // "tcp", "rtu" or "any"
  int unit_id = 1;
  std::chrono::milliseconds min_poll{0};
  bool has_watchdog = false;            // [device] watchdog = "register"
  std::optional<int> map_version;       // refuse a device reporting another MAP_VERSION
  bool armed_when_off = false;          // devices without an ARMED state: OFF with no fault counts as armed
  std::optional<double> wavelength_nm;  // fixed wavelength from the profile (devices that do not report it)
  std::map<std::string, SignalMap, std::less<>> signals;

  [[nodiscard]] const SignalMap* find(std::string_view signal) const;
};

// The logical signals a profile may map, and whether each is required.
struct SignalSpec {
  std::string_view name;
  bool required;
};
const std::vector<SignalSpec>& known_signals();

Result<DeviceProfile> parse_profile(std::string_view toml_text, std::string source_name);
Result<DeviceProfile> load_profile(const std::filesystem::path& path);
// `profile` is a path (contains '/' or ends in .toml) or a name looked up as NAME.toml in
// `search_dir`; "ramanbench-laser" is also built in, so the RBL-1 map needs no files.
Result<DeviceProfile> find_profile(std::string_view profile, const std::filesystem::path& search_dir);
std::string_view builtin_rbl1_profile_text();

// Raw register words <-> physical values, honouring type, word order and scale.
double decode_signal(const SignalMap& s, const std::uint16_t* words);
// Errors (naming the signal) when the value does not fit the register after scaling.
Result<std::vector<std::uint16_t>> encode_signal(const SignalMap& s, double value);

}  // namespace ramanbench::instruments
