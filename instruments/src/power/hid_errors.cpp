// HID transport error names and their mapping onto the project's error codes.
#include "ramanbench/instruments/power_meter_hid.hpp"

namespace ramanbench::instruments {

std::string_view to_string(HidErrc code) {
  switch (code) {
    case HidErrc::timeout: return "timeout";
    case HidErrc::no_device: return "no device";
    case HidErrc::io: return "i/o error";
    case HidErrc::access: return "access denied";
    case HidErrc::not_found: return "not found";
    case HidErrc::invalid: return "invalid";
  }
  return "?";
}

Error to_error(const HidError& e, std::string_view context) {
  Errc code = Errc::device;
  switch (e.code) {
    case HidErrc::timeout: code = Errc::timeout; break;
    case HidErrc::no_device:
    case HidErrc::not_found: code = Errc::not_found; break;
    case HidErrc::access: code = Errc::io_error; break;
    case HidErrc::io:
    case HidErrc::invalid: code = Errc::device; break;
  }
  return Error{code, std::string(context) + ": " + e.message};
}

}  // namespace ramanbench::instruments
