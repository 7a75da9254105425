// The Modbus laser driver: a LaserSource over any ModbusClient (libmodbus TCP/RTU or the
// in-process fake), configured by a DeviceProfile, with the failure policy of
// docs/protocols.md, "Modbus failure policy" (bounded reconnects with back-off, RTU sleep + flush, re-read after a
// timed-out write, a state read first after every reconnect) and the driver-side half of the
// laser-safety rules (emission only when armed + interlock closed + no fault; off on disconnect).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/laser_source.hpp"
#include "ramanbench/instruments/modbus_client.hpp"
#include "ramanbench/instruments/profile_device.hpp"

namespace ramanbench::instruments {

struct ModbusLaserOptions {
  std::string name = "laser";  // the URI, for messages
  // Observe only (`laser status`): never writes, so looking at a laser never switches it off.
  bool observe_only = false;
  std::optional<std::chrono::milliseconds> watchdog_timeout;  // written at connect (laser off only)
  std::optional<std::chrono::milliseconds> warmup;            // written at connect
  int max_consecutive_timeouts = 3;                           // then the link counts as lost
  std::vector<std::chrono::milliseconds> reconnect_backoff{
      std::chrono::milliseconds(500), std::chrono::milliseconds(1000), std::chrono::milliseconds(2000),
      std::chrono::milliseconds(5000)};
  int emission_attempts = 3;  // read-back verification retries (docs/protocols.md, "Driver-side laser safety")
  std::chrono::milliseconds rtu_flush_wait{300};  // >= one maximum RTU frame time at the line rate
};

class ModbusLaser final : public LaserSource {
 public:
  ModbusLaser(std::unique_ptr<ModbusClient> client, DeviceProfile profile, Clock& clock, ModbusLaserOptions options);
  ~ModbusLaser() override;
  ModbusLaser(const ModbusLaser&) = delete;
  ModbusLaser& operator=(const ModbusLaser&) = delete;

  Result<void> connect() override;
  void disconnect() override;
  [[nodiscard]] bool connected() const override { return connected_; }
  [[nodiscard]] const LaserIdentity& identity() const override { return identity_; }
  [[nodiscard]] std::string_view name() const override { return options_.name; }
  Result<void> set_power_mw(double power_mw) override;
  Result<void> set_wavelength_nm(double wavelength_nm) override;
  Result<void> arm() override;
  Result<void> enable_emission() override;
  Result<void> disable_emission() override;
  Result<LaserStatus> status() override;
  Result<void> heartbeat() override;
  [[nodiscard]] std::chrono::milliseconds watchdog_timeout() const override { return watchdog_timeout_; }

  // The device's current power set-point (what an earlier `set-power` left there).
  Result<double> power_setpoint_mw();
  // An acquisition run owns emission: after a reconnect the laser may stay on (docs/protocols.md, "Modbus failure policy").
  void set_emission_owner(bool owned) { owned_ = owned; }
  [[nodiscard]] bool link_lost() const { return link_lost_; }
  [[nodiscard]] int reconnects() const { return reconnects_; }
  [[nodiscard]] const DeviceProfile& profile() const { return profile_; }

 private:
  template <class T>
  Result<T> transact(const std::string& where, const std::function<ModbusResult<T>()>& call);
  Result<std::vector<std::uint16_t>> read_words(RegisterKind kind, int addr, int count, const std::string& where);
  Result<double> read_signal(const SignalMap& s);
  Result<void> write_signal(const SignalMap& s, double value);
  Result<void> ensure_link();
  Result<void> reopen(bool counted_as_reconnect);
  Result<void> after_reconnect();
  Result<void> connect_once();
  Result<LaserStatus> read_status();
  void apply_failure_policy(const ModbusError& e);
  Error make_error(const ModbusError& e, const std::string& where) const;
  Result<void> read_identity();
  Result<void> write_emission(bool on);
  LaserStatus decode_status(const std::vector<std::pair<const SignalMap*, double>>& values) const;

  std::unique_ptr<ModbusClient> client_;
  DeviceProfile profile_;
  Clock& clock_;
  ModbusLaserOptions options_;
  LaserIdentity identity_;
  std::chrono::milliseconds watchdog_timeout_{0};
  bool connected_ = false;
  bool link_lost_ = false;
  bool need_reopen_ = false;
  bool owned_ = false;
  bool enabling_ = false;  // an enable in progress owns emission through its own reconnect
  bool in_recovery_ = false;
  bool power_set_ = false;
  double power_setpoint_mw_ = 0.0;
  int consecutive_timeouts_ = 0;
  int reconnects_ = 0;
  std::size_t backoff_index_ = 0;
  Clock::TimePoint next_attempt_{};
  std::optional<ModbusFailure> last_failure_;
  std::uint16_t heartbeat_ = 0;
};

}  // namespace ramanbench::instruments
