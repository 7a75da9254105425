// Spectrometer URIs: usb://VID:PID[?serial=S] and sim:MODEL[?sample=NAME&laser=NM:MW|off].
// (A small parser of our own until the shared device_uri parser is unified with it.)
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

struct SpectrometerUri {
  enum class Kind { usb, sim } kind = Kind::usb;
  std::uint16_t vendor_id = 0;   // usb
  std::uint16_t product_id = 0;  // usb
  std::string sim_model;         // sim: "usb2000plus", "usb4000", "wasatch-785"
  std::map<std::string, std::string> query;

  [[nodiscard]] std::optional<std::string> param(const std::string& key) const;
};

Result<SpectrometerUri> parse_spectrometer_uri(std::string_view uri);

// "785:100" -> 785 nm, 100 mW; "off" -> not emitting.
struct LaserSpec {
  bool emitting = false;
  double wavelength_nm = 0;
  double power_mw = 0;
};
Result<LaserSpec> parse_laser_spec(std::string_view text);

}  // namespace ramanbench::instruments
