// Instrument URIs as used in plans and on the command line (docs/protocols.md, "Device URIs"):
//   sim:laser   sim:usb2000plus?sample=polystyrene   usb://2457:101e   hid://20ce:0011
//   modbus-tcp://127.0.0.1:1502?unit=1&profile=ramanbench-laser
//   modbus-rtu:///dev/ttyUSB0?baud=115200&unit=1
// Parsing only; what a scheme means is up to the driver that takes it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

struct DeviceUri {
  std::string scheme;            // "sim", "modbus-tcp", "modbus-rtu", "usb", "hid", "camera"
  std::string authority;         // text after "//" up to the path: "127.0.0.1:1502", "2457:101e"; empty for "sim:"
  std::string host;              // authority before the last ':' ("" if none); IPv6 in [brackets] is kept whole
  std::optional<unsigned> port;  // authority after the last ':' when it is all digits (<= 65535)
  std::string path;              // "/dev/ttyUSB0" for modbus-rtu, "laser" for "sim:laser"
  std::map<std::string, std::string, std::less<>> params;  // query, percent-decoded
  std::string text;                                        // the URI as given, for messages

  [[nodiscard]] std::optional<std::string> param(std::string_view key) const;
  // The parameter as an integer in [min, max]; `fallback` when absent; an error naming the key otherwise.
  [[nodiscard]] Result<long long> int_param(std::string_view key, long long fallback, long long min,
                                            long long max) const;
  // Errors unless every query key is in `known` (a typo never falls back silently).
  [[nodiscard]] Result<void> allow_only_params(std::initializer_list<std::string_view> known) const;
};

Result<DeviceUri> parse_device_uri(std::string_view text);

}  // namespace ramanbench::instruments
