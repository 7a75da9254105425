// Private helpers shared by the spectrometer drivers.
#pragma once

#include <cstdio>
#include <set>
#include <string>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments::detail {

// Logs each kind of device problem once per device, so a flood of bad frames is one line.
// "0x0a": opcodes in messages are written as the protocol documents write them.
inline std::string hex_byte(unsigned v) {
  static constexpr char k[] = "0123456789abcdef";
  return std::string("0x") + k[(v >> 4) & 15] + k[v & 15];
}

class LogOnce {
 public:
  void warn(const std::string& device, const std::string& kind, const std::string& message) {
    if (!seen_.insert(kind).second) return;
    std::fprintf(stderr, "ramanbench: %s: %s (further '%s' problems are counted, not logged)\n", device.c_str(),
                 message.c_str(), kind.c_str());
  }
  void reset() { seen_.clear(); }

 private:
  std::set<std::string> seen_;
};

// The averaging every USB driver accepts: 1 to 10000 scans.
inline Result<void> check_averaging(int scans) {
  if (scans < 1 || scans > 10000) return fail(Errc::invalid_argument, "averaging must be 1..10000 scans");
  return {};
}

}  // namespace ramanbench::instruments::detail
