// HID power-meter discovery for `ramanbench devices` and the udev rule for their hidraw nodes.
#include <cstdio>

#include "power/power_meter_codec.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"

namespace ramanbench::instruments {

std::vector<DiscoveredDevice> discover_power_meters() {
  std::vector<DiscoveredDevice> out;
  auto list = list_hid_devices(pwrsen::k_vendor_id, pwrsen::k_product_id);
  if (!list) {
    out.push_back({"hid-power-meter", "", "(hidapi unavailable)", list.error().message});
    return out;
  }
  for (const auto& d : *list) {
    DiscoveredDevice dev;
    dev.kind = "hid-power-meter";
    dev.uri = "hid://20ce:0011" + (d.serial.empty() ? std::string() : "?serial=" + d.serial);
    dev.name = (d.manufacturer.empty() ? std::string("Mini-Circuits") : d.manufacturer) + " " +
               (d.product.empty() ? std::string("PWR-SEN") : d.product);
    dev.detail = d.path;
    if (!d.access_problem.empty())
      dev.detail +=
          "; cannot open (" + d.access_problem + "): install assets/udev/60-ramanbench.rules (see README) and replug";
    out.push_back(std::move(dev));
  }
  return out;
}

std::string power_meter_udev_rules() {
  // A `usb` rule does not cover /dev/hidrawN; the hidraw node matches on its USB parent.
  return "# Mini-Circuits PWR-SEN power sensors (HID)\n"
         "SUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"20ce\", ATTRS{idProduct}==\"0011\", TAG+=\"uaccess\", "
         "GROUP=\"plugdev\", MODE=\"0660\"\n";
}

}  // namespace ramanbench::instruments
