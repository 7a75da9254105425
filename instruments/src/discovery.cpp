// Discovery for `ramanbench devices`: the known USB spectrometer table (shared with the udev
// rules), libusb enumeration, hidapi enumeration, serial ports and configured instruments.
#include "ramanbench/instruments/discovery.hpp"

#include <hidapi/hidapi.h>

#include <algorithm>
#include <cstdio>
#include <system_error>

#include "spectrometer/ocean_model.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/instruments/usb_transport.hpp"
#include "spectrometer/wasatch_model.hpp"
#include "ramanbench/base/config_table.hpp"

namespace ramanbench::instruments {
namespace {

std::string hex4(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v);
  return b;
}

std::string narrow(const wchar_t* w) {
  std::string s;
  if (!w) return s;
  for (; *w; ++w) s += *w < 128 ? static_cast<char>(*w) : '?';
  return s;
}

}  // namespace

std::vector<KnownUsbModel> known_usb_spectrometers() {
  std::vector<KnownUsbModel> out;
  for (const auto& m : ocean_models()) out.push_back({k_ocean_vendor_id, m.product_id, m.name, KnownUsbDriver::ocean});
  for (const auto& m : wasatch_models())
    out.push_back({k_wasatch_vendor_id, m.product_id, m.name, KnownUsbDriver::wasatch});
  return out;
}

const KnownUsbModel* find_known_usb_spectrometer(std::uint16_t vid, std::uint16_t pid) {
  static const auto table = known_usb_spectrometers();
  for (const auto& m : table)
    if (m.vendor_id == vid && m.product_id == pid) return &m;
  return nullptr;
}

std::vector<DiscoveredDevice> discover_usb_spectrometers() {
  std::vector<DiscoveredDevice> out;
  auto list = list_usb_devices();
  if (!list) {
    out.push_back({"usb-spectrometer", "", "(libusb unavailable)", list.error().message});
    return out;
  }
  for (const auto& d : *list) {
    const auto* known = find_known_usb_spectrometer(d.vendor_id, d.product_id);
    if (!known) continue;
    DiscoveredDevice dev;
    dev.kind = "usb-spectrometer";
    dev.uri = "usb://" + hex4(d.vendor_id) + ":" + hex4(d.product_id) + (d.serial.empty() ? "" : "?serial=" + d.serial);
    dev.name = std::string(known->driver == KnownUsbDriver::ocean ? "Ocean Optics " : "Wasatch Photonics ") +
               std::string(known->name);
    dev.detail = "bus " + std::to_string(d.bus) + " address " + std::to_string(d.address);
    if (!d.access_problem.empty())
      dev.detail +=
          "; cannot open (" + d.access_problem + "): install assets/udev/60-ramanbench.rules (see README) and replug";
    out.push_back(std::move(dev));
  }
  return out;
}

std::vector<DiscoveredDevice> discover_hid_devices() {
  std::vector<DiscoveredDevice> out;
  if (hid_init() != 0) return out;
  hid_device_info* list = hid_enumerate(0, 0);
  for (auto* d = list; d; d = d->next) {
    DiscoveredDevice dev;
    dev.kind = "hid";
    dev.uri = "hid://" + hex4(d->vendor_id) + ":" + hex4(d->product_id);
    dev.name = narrow(d->manufacturer_string) + " " + narrow(d->product_string);
    dev.detail = std::string(d->path ? d->path : "") +
                 (d->serial_number && *d->serial_number ? " serial " + narrow(d->serial_number) : "");
    out.push_back(std::move(dev));
  }
  hid_free_enumeration(list);
  return out;
}

std::vector<DiscoveredDevice> discover_serial_ports(const std::filesystem::path& dev_root) {
  std::vector<DiscoveredDevice> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dev_root, ec)) {
    const auto name = e.path().filename().string();
    if (!(name.starts_with("ttyUSB") || name.starts_with("ttyACM"))) continue;
    out.push_back({"serial", "modbus-rtu://" + e.path().string(), name, "serial port"});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.uri < b.uri; });
  return out;
}

std::vector<DiscoveredDevice> discover_configured(const std::filesystem::path& dir) {
  std::vector<DiscoveredDevice> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".toml") continue;
    auto doc = ConfigDocument::load(e.path());
    if (!doc) {
      out.push_back({"configured", "", e.path().filename().string(), doc.error().message});
      continue;
    }
    const auto root = (*doc)->root();
    auto uri = root.string("uri");
    if (!uri || !*uri) continue;
    auto name = root.string_or("name", e.path().stem().string());
    out.push_back({"configured", **uri, name ? *name : e.path().stem().string(), e.path().string()});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.uri < b.uri; });
  return out;
}

std::string udev_rules_text() {
  std::string s =
      "# RamanBench: access to USB spectrometers for logged-in users (uaccess) and the plugdev group.\n"
      "# Generated from the model table in instruments/ (ramanbench::instruments::udev_rules_text).\n"
      "# Install: sudo install -m 0644 assets/udev/60-ramanbench.rules /etc/udev/rules.d/ && "
      "sudo udevadm control --reload-rules && sudo udevadm trigger\n";
  for (const auto& m : known_usb_spectrometers()) {
    s += "# " + std::string(m.driver == KnownUsbDriver::ocean ? "Ocean Optics " : "Wasatch Photonics ") +
         std::string(m.name) + "\n";
    s += "SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"" + hex4(m.vendor_id) +
         "\", ATTR{idProduct}==\"" + hex4(m.product_id) + "\", TAG+=\"uaccess\", GROUP=\"plugdev\", MODE=\"0660\"\n";
  }
  s += power_meter_udev_rules();
  return s;
}

}  // namespace ramanbench::instruments
