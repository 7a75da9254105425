// The HID transport seam the power-meter driver talks through (write a report, read one with
// a timeout), its hidapi implementation (hidapi_transport.cpp, the only power-meter file that
// includes <hidapi.h>), the PWR-SEN driver over any transport, and HID power-meter discovery.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/power_meter.hpp"

namespace ramanbench::instruments {

enum class HidErrc { timeout, no_device, io, access, not_found, invalid };
std::string_view to_string(HidErrc code);

struct HidError {
  HidErrc code = HidErrc::io;
  std::string message;
};

template <class T>
using HidResult = tl::expected<T, HidError>;

inline tl::unexpected<HidError> hid_fail(HidErrc code, std::string message) {
  return tl::unexpected<HidError>(HidError{code, std::move(message)});
}

// An unplugged device is not_found, a timeout is timeout, the rest device (io for EACCES etc.).
Error to_error(const HidError& e, std::string_view context);

struct HidDeviceInfo {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string path;  // /dev/hidrawN
  std::string serial;
  std::string manufacturer;
  std::string product;
  std::uint16_t release_number = 0;  // bcdDevice
  int interface_number = -1;
  std::string access_problem;  // listing only: why the node cannot be opened read-write
};

using HidTimeout = std::chrono::milliseconds;

class HidTransport {
 public:
  virtual ~HidTransport() = default;
  // `data` starts with the report ID (0x00 for devices without numbered reports).
  virtual HidResult<std::size_t> write(std::span<const std::uint8_t> data) = 0;
  // One input report; timeout when none arrives in time (a zero timeout only looks).
  virtual HidResult<std::size_t> read(std::span<std::uint8_t> buffer, HidTimeout timeout) = 0;
  [[nodiscard]] virtual const HidDeviceInfo& description() const = 0;
};

using HidOpener = std::function<HidResult<std::unique_ptr<HidTransport>>()>;

struct HidSelector {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::optional<std::string> serial;
};

// Real hidapi (hidraw backend): the first device matching the selector.
HidResult<std::unique_ptr<HidTransport>> open_hidapi_transport(const HidSelector& selector);
HidOpener hidapi_opener(const HidSelector& selector);
// Attached HID devices with this VID:PID (0:0 = every HID device).
HidResult<std::vector<HidDeviceInfo>> list_hid_devices(std::uint16_t vendor_id = 0, std::uint16_t product_id = 0);

struct PwrSenOptions {
  std::string uri;  // for messages and the identity
  PowerMeterProfile profile = PowerMeterProfile::optical;
  HidTimeout reply_timeout{1000};          // low-noise conversions take ~100 ms; generous margin
  Clock::Duration poll_interval = std::chrono::milliseconds(200);  // 5 Hz [D]
  std::shared_ptr<Clock> clock;            // default: the steady clock
  int drain_limit = 16;                    // stale reports discarded before each request
};

// Opens the transport, drains stale reports, reads model and serial, sets low-noise mode.
Result<std::unique_ptr<PowerMeter>> open_pwrsen_power_meter(HidOpener opener, PwrSenOptions options);

// `ramanbench devices`: attached PWR-SEN sensors with the URI that opens each one.
std::vector<DiscoveredDevice> discover_power_meters();
// udev rules giving users access to the sensors' /dev/hidrawN (instruments.md §7.1).
std::string power_meter_udev_rules();

}  // namespace ramanbench::instruments
