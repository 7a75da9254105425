// The USB transport seam: the few transfer kinds the spectrometer drivers need, with
// std::chrono timeouts and typed errors. The real implementation is libusb (usb_libusb.cpp,
// the only file that includes <libusb.h>); the simulators implement it in-process.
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

enum class UsbErrc { timeout, stall, no_device, io, overflow, access, not_found, invalid };
std::string_view to_string(UsbErrc code);

using UsbError = TransportError<UsbErrc>;
template <class T>
using UsbResult = TransportResult<UsbErrc, T>;
inline constexpr auto usb_fail = &transport_fail<UsbErrc>;

// Maps a transport error onto the project's error codes: an unplugged device is not_found,
// a timeout is timeout, everything else is device (or io for the operating system's refusal).
Error to_error(const UsbError& e, std::string_view context);

// bmRequestType, bRequest, wValue, wIndex of a control transfer (wLength is the span size).
struct ControlSetup {
  std::uint8_t request_type = 0;
  std::uint8_t request = 0;
  std::uint16_t value = 0;
  std::uint16_t index = 0;
};

struct UsbEndpointInfo {
  std::uint8_t address = 0;
  std::uint16_t max_packet_size = 0;
};

struct UsbDeviceDescription {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;  // from the string descriptor, empty when absent
  int speed_mbps = 0;  // 12 full speed, 480 high speed
  std::vector<UsbEndpointInfo> endpoints;
  int bus = 0;
  int address = 0;
  std::string access_problem;  // listing only: why the device could not be opened
};

using UsbTimeout = std::chrono::milliseconds;

class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  virtual UsbResult<std::size_t> control_out(const ControlSetup& setup, std::span<const std::uint8_t> data,
                                             UsbTimeout timeout) = 0;
  virtual UsbResult<std::size_t> control_in(const ControlSetup& setup, std::span<std::uint8_t> buffer,
                                            UsbTimeout timeout) = 0;
  virtual UsbResult<std::size_t> bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data,
                                          UsbTimeout timeout) = 0;
  virtual UsbResult<std::size_t> bulk_in(std::uint8_t endpoint, std::span<std::uint8_t> buffer, UsbTimeout timeout) = 0;
  [[nodiscard]] virtual const UsbDeviceDescription& description() const = 0;

  // wMaxPacketSize from the descriptors (0 for an unknown endpoint).
  [[nodiscard]] std::uint16_t max_packet_size(std::uint8_t endpoint) const;
};

// Opens a transport again after an unplug; the drivers call it when they reconnect.
using UsbOpener = std::function<UsbResult<std::unique_ptr<UsbTransport>>()>;

// Which device to open through libusb.
struct UsbSelector {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::optional<std::string> serial;
};

// Real libusb: finds the first device matching the selector, opens it and claims interface 0.
UsbResult<std::unique_ptr<UsbTransport>> open_libusb_transport(const UsbSelector& selector);
UsbOpener libusb_opener(const UsbSelector& selector);

// Every attached USB device (VID, PID, bus, address; serial when readable without claiming).
UsbResult<std::vector<UsbDeviceDescription>> list_usb_devices();

}  // namespace ramanbench::instruments
