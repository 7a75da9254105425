// What kind of device a URI opens, and the simulators anyone can connect to. Front ends ask
// here instead of testing URI prefixes themselves (docs/protocols.md, "Device URIs").
#pragma once

#include <string_view>
#include <vector>

#include "ramanbench/instruments/discovery.hpp"

namespace ramanbench::instruments {

enum class DeviceKind { laser, spectrometer, power_meter };

// By scheme: modbus-tcp/modbus-rtu are lasers, hid a power meter, usb and camera spectrometers;
// "sim:" by the simulator's name (sim:laser, sim:power-meter, every other sim: a
// spectrometer). A URI of no known scheme is taken for a spectrometer, whose opener then says
// what is wrong with it.
DeviceKind classify_uri(std::string_view uri);

// The built-in simulators with a typical query each, as discovery lists them (kind
// "simulator"): the RBL-1 laser, the Wasatch WP-785, the Ocean USB4000 and USB2000+, the
// PWR-SEN power meter.
std::vector<DiscoveredDevice> simulator_catalog();

}  // namespace ramanbench::instruments
