// Names for laser states and fault bits.
#include "ramanbench/instruments/laser_source.hpp"

namespace ramanbench::instruments {

std::string_view to_string(LaserState s) {
  switch (s) {
    case LaserState::off: return "OFF";
    case LaserState::armed: return "ARMED";
    case LaserState::warmup: return "WARMUP";
    case LaserState::emitting: return "EMITTING";
    case LaserState::fault: return "FAULT";
    case LaserState::unknown: return "UNKNOWN";
  }
  return "UNKNOWN";
}

std::string describe_faults(std::uint16_t bits) {
  static const char* const names[16] = {"interlock",      "watchdog",
                                        "diode_overtemp", "tec",
                                        "overcurrent",    "power_deviation",
                                        "supply",         "wavelength_unlocked",
                                        "bit8",           "bit9",
                                        "bit10",          "bit11",
                                        "bit12",          "bit13",
                                        "bit14",          "internal"};
  std::string out;
  for (int i = 0; i < 16; ++i)
    if (bits & (1u << i)) out += (out.empty() ? "" : ",") + std::string(names[i]);
  return out.empty() ? "none" : out;
}

}  // namespace ramanbench::instruments
