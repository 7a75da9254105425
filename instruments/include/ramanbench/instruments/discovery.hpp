// Device discovery for `ramanbench devices`: USB spectrometers from the known VID:PID table,
// HID devices, serial ports and instruments named in configuration files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

enum class KnownUsbDriver { ocean, wasatch };

struct KnownUsbModel {
  std::uint16_t vendor_id;
  std::uint16_t product_id;
  std::string_view name;
  KnownUsbDriver driver;
};
std::vector<KnownUsbModel> known_usb_spectrometers();
const KnownUsbModel* find_known_usb_spectrometer(std::uint16_t vid, std::uint16_t pid);

struct DiscoveredDevice {
  std::string kind;    // "usb-spectrometer", "hid", "serial", "configured"
  std::string uri;     // how to open it
  std::string name;    // model or description
  std::string detail;  // serial, path, access problem...
};

std::vector<DiscoveredDevice> discover_usb_spectrometers();
std::vector<DiscoveredDevice> discover_hid_devices();
std::vector<DiscoveredDevice> discover_serial_ports(const std::filesystem::path& dev_root = "/dev");
// Every *.toml under `dir` with a top-level `uri = "..."` (and optional `name`).
std::vector<DiscoveredDevice> discover_configured(const std::filesystem::path& dir);

// The udev rules for every known USB spectrometer (docs/protocols.md, "udev rules").
std::string udev_rules_text();

}  // namespace ramanbench::instruments
