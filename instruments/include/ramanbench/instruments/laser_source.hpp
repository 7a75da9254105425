// The LaserSource interface: what the app core needs from an excitation laser, whatever the
// transport. Units are in the names; every call returns a Result, never throws.
//
// Thread contract: not thread-safe. One thread owns a LaserSource and makes every call on it
// (core::LaserWorker or bench::LaserControl; docs/architecture.md, "Device workers"); others
// read that thread's published snapshots.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

enum class LaserState : std::uint8_t { off, armed, warmup, emitting, fault, unknown };
std::string_view to_string(LaserState s);

// Fault bits of RBL-1 IR7 (docs/protocols.md, "RBL-1 fault bits"); profiles of other devices map onto these.
namespace laser_fault {
inline constexpr std::uint16_t interlock = 1u << 0;
inline constexpr std::uint16_t watchdog = 1u << 1;
inline constexpr std::uint16_t diode_overtemp = 1u << 2;
inline constexpr std::uint16_t tec = 1u << 3;
inline constexpr std::uint16_t overcurrent = 1u << 4;
inline constexpr std::uint16_t power_deviation = 1u << 5;
inline constexpr std::uint16_t supply = 1u << 6;
inline constexpr std::uint16_t wavelength_unlocked = 1u << 7;
inline constexpr std::uint16_t internal = 1u << 15;
}  // namespace laser_fault
std::string describe_faults(std::uint16_t bits);  // "interlock,watchdog" or "none"

struct LaserIdentity {
  std::string model;     // profile's device name
  std::string firmware;  // "1.2" or "" when the device does not report it
  int map_version = 0;   // RBL-1 MAP_VERSION, 0 when absent
  double max_power_mw = 0.0;
  double tune_min_nm = 0.0;  // min == max: fixed-wavelength laser
  double tune_max_nm = 0.0;
  bool has_watchdog = false;   // false: "no device watchdog" (host-side only)
  bool has_interlock = false;  // false: "interlock not readable"
};

struct LaserStatus {
  LaserState state = LaserState::unknown;
  std::optional<double> actual_power_mw;
  std::optional<double> actual_wavelength_nm;
  std::optional<double> diode_temp_c;
  std::optional<double> tec_temp_c;
  std::optional<bool> interlock_closed;  // nullopt: not readable on this device
  bool shutter_open = false;
  bool diode_current_on = false;
  bool tec_stable = false;
  std::uint16_t fault_bits = 0;
  std::chrono::steady_clock::time_point
      read_at{};  // when the status request was sent: the state is at least this recent
};

class LaserSource {
 public:
  virtual ~LaserSource() = default;
  // Connects, reads identity once, and leaves emission off (a connect never starts a laser).
  virtual Result<void> connect() = 0;
  // Switches emission off (best effort) and closes the link.
  virtual void disconnect() = 0;
  [[nodiscard]] virtual bool connected() const = 0;
  [[nodiscard]] virtual const LaserIdentity& identity() const = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;  // for messages: the URI

  virtual Result<void> set_power_mw(double power_mw) = 0;
  virtual Result<void> set_wavelength_nm(double wavelength_nm) = 0;
  // Clears latched faults whose cause is gone; the device then arms itself when ready.
  virtual Result<void> arm() = 0;
  // Requests emission, reads it back and retries on mismatch; refuses unless ARMED with a power set.
  virtual Result<void> enable_emission() = 0;
  // Switches emission off and verifies by read-back (retried); the most important call.
  virtual Result<void> disable_emission() = 0;
  virtual Result<LaserStatus> status() = 0;
  // One beat for the device watchdog; the app core calls it only while its lease is valid.
  virtual Result<void> heartbeat() = 0;
  [[nodiscard]] virtual std::chrono::milliseconds watchdog_timeout() const = 0;
};

}  // namespace ramanbench::instruments
