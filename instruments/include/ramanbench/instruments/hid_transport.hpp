// The HID transport seam the power-meter driver and the simulated sensor both talk through
// (write a report, read one with a timeout), and its hidapi implementation (hidapi_transport.cpp,
// the only file that includes <hidapi.h>).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/instruments/transport_error.hpp"

namespace ramanbench::instruments {

enum class HidErrc { timeout, no_device, io, access, not_found, invalid };
std::string_view to_string(HidErrc code);

using HidError = TransportError<HidErrc>;
template <class T>
using HidResult = TransportResult<HidErrc, T>;
inline constexpr auto hid_fail = &transport_fail<HidErrc>;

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

}  // namespace ramanbench::instruments
