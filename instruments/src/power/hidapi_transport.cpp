// The HidTransport over hidapi's hidraw backend: enumeration by VID:PID (serial from the HID
// uevent), open by path, write with the report-ID prefix as given, read with poll timeouts.
// hidapi reports a vanished device as -1 from read or write; that is no_device here.
#include <hidapi/hidapi.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>

#include "ramanbench/instruments/power_meter_hid.hpp"

namespace ramanbench::instruments {
namespace {

std::string narrow(const wchar_t* w) {
  std::string s;
  if (!w) return s;
  for (; *w; ++w) s += *w > 0 && *w < 128 ? static_cast<char>(*w) : '?';
  return s;
}

std::string last_error(hid_device* dev) {
  const std::string s = narrow(hid_error(dev));
  return s.empty() || s == "Success" ? "device disconnected" : s;
}

HidResult<void> init_once() {
  static std::once_flag once;
  static int rc = 0;
  std::call_once(once, [] { rc = hid_init(); });
  if (rc != 0) return hid_fail(HidErrc::io, "hid_init failed: " + narrow(hid_error(nullptr)));
  return {};
}

HidDeviceInfo to_info(const hid_device_info& d) {
  HidDeviceInfo i;
  i.vendor_id = d.vendor_id;
  i.product_id = d.product_id;
  i.path = d.path ? d.path : "";
  i.serial = narrow(d.serial_number);
  i.manufacturer = narrow(d.manufacturer_string);
  i.product = narrow(d.product_string);
  i.release_number = d.release_number;
  i.interface_number = d.interface_number;
  return i;
}

class HidapiTransport final : public HidTransport {
 public:
  HidapiTransport(hid_device* dev, HidDeviceInfo info) : dev_(dev), info_(std::move(info)) {}
  ~HidapiTransport() override { hid_close(dev_); }
  HidapiTransport(const HidapiTransport&) = delete;
  HidapiTransport& operator=(const HidapiTransport&) = delete;

  HidResult<std::size_t> write(std::span<const std::uint8_t> data) override {
    const int n = hid_write(dev_, data.data(), data.size());
    if (n < 0) return hid_fail(HidErrc::no_device, "hid_write on " + info_.path + ": " + last_error(dev_));
    return static_cast<std::size_t>(n);
  }

  HidResult<std::size_t> read(std::span<std::uint8_t> buffer, HidTimeout timeout) override {
    const int n = hid_read_timeout(dev_, buffer.data(), buffer.size(), static_cast<int>(timeout.count()));
    if (n < 0) return hid_fail(HidErrc::no_device, "hid_read on " + info_.path + ": " + last_error(dev_));
    if (n == 0)
      return hid_fail(HidErrc::timeout,
                      "no input report on " + info_.path + " within " + std::to_string(timeout.count()) + " ms");
    return static_cast<std::size_t>(n);
  }

  [[nodiscard]] const HidDeviceInfo& description() const override { return info_; }

 private:
  hid_device* dev_;
  HidDeviceInfo info_;
};

}  // namespace

HidResult<std::vector<HidDeviceInfo>> list_hid_devices(std::uint16_t vendor_id, std::uint16_t product_id) {
  if (auto r = init_once(); !r) return tl::unexpected(r.error());
  std::vector<HidDeviceInfo> out;
  hid_device_info* list = hid_enumerate(vendor_id, product_id);
  for (auto* d = list; d; d = d->next) {
    auto info = to_info(*d);
    if (!info.path.empty() && ::access(info.path.c_str(), R_OK | W_OK) != 0)
      info.access_problem = "no read-write access to " + info.path;
    out.push_back(std::move(info));
  }
  hid_free_enumeration(list);
  return out;
}

HidResult<std::unique_ptr<HidTransport>> open_hidapi_transport(const HidSelector& selector) {
  auto list = list_hid_devices(selector.vendor_id, selector.product_id);
  if (!list) return tl::unexpected(list.error());
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", selector.vendor_id, selector.product_id);
  for (const auto& info : *list) {
    if (selector.serial && info.serial != *selector.serial) continue;
    hid_device* dev = hid_open_path(info.path.c_str());
    if (!dev) {
      const std::string why = narrow(hid_error(nullptr));
      return hid_fail(
          info.access_problem.empty() ? HidErrc::io : HidErrc::access,
          "cannot open " + info.path + " (" + ids + "): " + (why.empty() ? "hid_open_path failed" : why) +
              (info.access_problem.empty() ? "" : "; install assets/udev/60-ramanbench.rules (see README)"));
    }
    return std::unique_ptr<HidTransport>(std::make_unique<HidapiTransport>(dev, info));
  }
  return hid_fail(HidErrc::not_found, std::string("no HID device ") + ids +
                                          (selector.serial ? " with serial " + *selector.serial : "") + " is attached");
}

HidOpener hidapi_opener(const HidSelector& selector) {
  return [selector] { return open_hidapi_transport(selector); };
}

}  // namespace ramanbench::instruments
