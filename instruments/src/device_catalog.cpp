// URI kinds and the simulator catalogue (device_catalog.hpp).
#include "ramanbench/instruments/device_catalog.hpp"

#include "ramanbench/instruments/device_uri.hpp"

namespace ramanbench::instruments {

DeviceKind classify_uri(std::string_view uri) {
  const auto u = parse_device_uri(uri);
  if (!u) return DeviceKind::spectrometer;
  if (u->scheme == "modbus-tcp" || u->scheme == "modbus-rtu") return DeviceKind::laser;
  if (u->scheme == "hid") return DeviceKind::power_meter;
  if (u->scheme == "sim") {
    if (u->path == "laser") return DeviceKind::laser;
    if (u->path == "power-meter") return DeviceKind::power_meter;
  }
  return DeviceKind::spectrometer;
}

std::vector<DiscoveredDevice> simulator_catalog() {
  return {{"simulator", "sim:laser", "RBL-1 laser (simulated, Modbus register model)", "770..800 nm, 500 mW"},
          {"simulator", "sim:wasatch-785?sample=polystyrene", "Wasatch WP-785 (simulated)", "polystyrene sample"},
          {"simulator", "sim:usb4000?sample=cyclohexane", "Ocean USB4000 (simulated)", "cyclohexane sample"},
          {"simulator", "sim:usb2000plus?sample=polystyrene", "Ocean USB2000+ (simulated)", "polystyrene sample"},
          {"simulator", "sim:power-meter?coupling=0.5&noise_mw=0.05", "Mini-Circuits PWR-SEN-6GHS+ (simulated)",
           "power at the sample: half the laser's"}};
}

}  // namespace ramanbench::instruments
