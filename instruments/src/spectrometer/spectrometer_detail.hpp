// Private helpers shared by the spectrometer drivers.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/instruments/usb_transport.hpp"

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

// The averaging every USB driver accepts: 1 to 10000 scans, stored in `averaging` when valid.
inline Result<void> set_averaging(int scans, int& averaging) {
  if (scans < 1 || scans > 10000) return fail(Errc::invalid_argument, "averaging must be 1..10000 scans");
  averaging = scans;
  return {};
}

// One bulk IN read of `bytes` appended to `frame`: the buffer is rounded up to a multiple of
// the endpoint's wMaxPacketSize (a short last packet ends the transfer), and what arrived is
// kept for the caller to check against the frame's length.
inline Result<void> append_bulk_in(UsbTransport& usb, std::uint8_t ep, std::size_t bytes, UsbTimeout timeout,
                                   std::vector<std::uint8_t>& frame, const std::string& what) {
  const std::size_t mps = std::max<std::size_t>(1, usb.max_packet_size(ep));
  std::vector<std::uint8_t> buf((bytes + mps - 1) / mps * mps);
  auto r = usb.bulk_in(ep, buf, timeout);
  if (!r) return tl::unexpected(to_error(r.error(), what));
  frame.insert(frame.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*r));
  return {};
}

}  // namespace ramanbench::instruments::detail
