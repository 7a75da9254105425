// Transport-independent helpers of the USB seam.
#include "ramanbench/instruments/usb_transport.hpp"

#include <string>

namespace ramanbench::instruments {

std::string_view to_string(UsbErrc code) {
  switch (code) {
    case UsbErrc::timeout: return "timeout";
    case UsbErrc::stall: return "stall";
    case UsbErrc::no_device: return "no device";
    case UsbErrc::io: return "i/o error";
    case UsbErrc::overflow: return "overflow";
    case UsbErrc::access: return "access denied";
    case UsbErrc::not_found: return "not found";
    case UsbErrc::invalid: return "invalid";
  }
  return "?";
}

Error to_error(const UsbError& e, std::string_view context) {
  Errc code = Errc::device;
  switch (e.code) {
    case UsbErrc::timeout: code = Errc::timeout; break;
    case UsbErrc::no_device:
    case UsbErrc::not_found: code = Errc::not_found; break;
    case UsbErrc::access:
    case UsbErrc::io: code = Errc::io_error; break;
    case UsbErrc::invalid: code = Errc::invalid_argument; break;
    default: break;
  }
  std::string msg(context);
  msg += ": usb ";
  msg += to_string(e.code);
  if (!e.message.empty()) msg += " (" + e.message + ")";
  return Error{code, std::move(msg)};
}

std::uint16_t UsbTransport::max_packet_size(std::uint8_t endpoint) const {
  for (const auto& ep : description().endpoints)
    if (ep.address == endpoint) return ep.max_packet_size;
  return 0;
}

}  // namespace ramanbench::instruments
