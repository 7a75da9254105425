// The real USB transport over libusb-1.0 — the only file that includes <libusb.h>.
// Packet sizes come from the descriptors (docs/protocols.md, "USB packet sizes"); a stalled bulk endpoint is
// cleared so the next transfer can proceed.
#include <libusb.h>

#include <mutex>

#include "ramanbench/instruments/usb_transport.hpp"

namespace ramanbench::instruments {
namespace {

libusb_context* context() {
  static libusb_context* ctx = [] {
    libusb_context* c = nullptr;
    if (libusb_init(&c) != 0) return static_cast<libusb_context*>(nullptr);
    return c;
  }();
  return ctx;
}

UsbError usb_error(int rc, std::string what) {
  UsbErrc code = UsbErrc::io;
  switch (rc) {
    case LIBUSB_ERROR_TIMEOUT: code = UsbErrc::timeout; break;
    case LIBUSB_ERROR_PIPE: code = UsbErrc::stall; break;
    case LIBUSB_ERROR_NO_DEVICE: code = UsbErrc::no_device; break;
    case LIBUSB_ERROR_OVERFLOW: code = UsbErrc::overflow; break;
    case LIBUSB_ERROR_ACCESS: code = UsbErrc::access; break;
    case LIBUSB_ERROR_NOT_FOUND: code = UsbErrc::not_found; break;
    case LIBUSB_ERROR_INVALID_PARAM: code = UsbErrc::invalid; break;
    default: break;
  }
  return UsbError{code, std::move(what) + ": " + libusb_error_name(rc)};
}

unsigned to_ms(UsbTimeout t) { return t.count() <= 0 ? 1u : static_cast<unsigned>(t.count()); }

std::string read_serial(libusb_device_handle* h, std::uint8_t index) {
  if (index == 0) return {};
  unsigned char buf[128];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  if (n <= 0) return {};
  return std::string(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
}

UsbDeviceDescription describe(libusb_device* dev, const libusb_device_descriptor& dd) {
  UsbDeviceDescription d;
  d.vendor_id = dd.idVendor;
  d.product_id = dd.idProduct;
  d.bus = libusb_get_bus_number(dev);
  d.address = libusb_get_device_address(dev);
  switch (libusb_get_device_speed(dev)) {
    case LIBUSB_SPEED_LOW: d.speed_mbps = 1; break;
    case LIBUSB_SPEED_FULL: d.speed_mbps = 12; break;
    case LIBUSB_SPEED_HIGH: d.speed_mbps = 480; break;
    case LIBUSB_SPEED_SUPER: d.speed_mbps = 5000; break;
    default: d.speed_mbps = 0; break;
  }
  libusb_config_descriptor* cfg = nullptr;
  if (libusb_get_active_config_descriptor(dev, &cfg) == 0 || libusb_get_config_descriptor(dev, 0, &cfg) == 0) {
    for (int i = 0; i < cfg->bNumInterfaces; ++i)
      for (int a = 0; a < cfg->interface[i].num_altsetting; ++a) {
        const auto& alt = cfg->interface[i].altsetting[a];
        for (int e = 0; e < alt.bNumEndpoints; ++e)
          d.endpoints.push_back({alt.endpoint[e].bEndpointAddress, alt.endpoint[e].wMaxPacketSize});
      }
    libusb_free_config_descriptor(cfg);
  }
  return d;
}

class LibusbTransport final : public UsbTransport {
 public:
  LibusbTransport(libusb_device_handle* h, UsbDeviceDescription d) : handle_(h), description_(std::move(d)) {}
  ~LibusbTransport() override {
    libusb_release_interface(handle_, 0);
    libusb_close(handle_);
  }
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  UsbResult<std::size_t> control_out(const ControlSetup& s, std::span<const std::uint8_t> data, UsbTimeout t) override {
    // libusb takes a non-const buffer for both directions; it does not write an OUT buffer.
    const int rc = libusb_control_transfer(handle_, s.request_type, s.request, s.value, s.index,
                                           const_cast<unsigned char*>(data.data()),
                                           static_cast<std::uint16_t>(data.size()), to_ms(t));
    if (rc < 0) return tl::unexpected(usb_error(rc, "control out"));
    return static_cast<std::size_t>(rc);
  }
  UsbResult<std::size_t> control_in(const ControlSetup& s, std::span<std::uint8_t> buf, UsbTimeout t) override {
    const int rc = libusb_control_transfer(handle_, s.request_type, s.request, s.value, s.index, buf.data(),
                                           static_cast<std::uint16_t>(buf.size()), to_ms(t));
    if (rc < 0) return tl::unexpected(usb_error(rc, "control in"));
    return static_cast<std::size_t>(rc);
  }
  UsbResult<std::size_t> bulk_out(std::uint8_t ep, std::span<const std::uint8_t> data, UsbTimeout t) override {
    int done = 0;
    const int rc = libusb_bulk_transfer(handle_, ep, const_cast<unsigned char*>(data.data()),
                                        static_cast<int>(data.size()), &done, to_ms(t));
    return finish(rc, done, ep, "bulk out");
  }
  UsbResult<std::size_t> bulk_in(std::uint8_t ep, std::span<std::uint8_t> buf, UsbTimeout t) override {
    int done = 0;
    const int rc = libusb_bulk_transfer(handle_, ep, buf.data(), static_cast<int>(buf.size()), &done, to_ms(t));
    return finish(rc, done, ep, "bulk in");
  }
  [[nodiscard]] const UsbDeviceDescription& description() const override { return description_; }

 private:
  UsbResult<std::size_t> finish(int rc, int done, std::uint8_t ep, const char* what) {
    if (rc == LIBUSB_ERROR_PIPE) libusb_clear_halt(handle_, ep);
    if (rc != 0) return tl::unexpected(usb_error(rc, std::string(what) + " ep " + std::to_string(ep)));
    return static_cast<std::size_t>(done);
  }
  libusb_device_handle* handle_;
  UsbDeviceDescription description_;
};

}  // namespace

UsbResult<std::unique_ptr<UsbTransport>> open_libusb_transport(const UsbSelector& sel) {
  auto* ctx = context();
  if (!ctx) return usb_fail(UsbErrc::io, "libusb_init failed");
  libusb_device** list = nullptr;
  const auto n = libusb_get_device_list(ctx, &list);
  if (n < 0) return tl::unexpected(usb_error(static_cast<int>(n), "list devices"));
  UsbResult<std::unique_ptr<UsbTransport>> result = usb_fail(UsbErrc::not_found, "no device matches");
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor dd{};
    if (libusb_get_device_descriptor(list[i], &dd) != 0) continue;
    if (dd.idVendor != sel.vendor_id || dd.idProduct != sel.product_id) continue;
    libusb_device_handle* h = nullptr;
    if (int rc = libusb_open(list[i], &h); rc != 0) {
      result = tl::unexpected(usb_error(rc, "open"));
      continue;
    }
    auto d = describe(list[i], dd);
    d.serial = read_serial(h, dd.iSerialNumber);
    if (sel.serial && d.serial != *sel.serial) {
      libusb_close(h);
      continue;
    }
    libusb_set_auto_detach_kernel_driver(h, 1);
    if (int rc = libusb_claim_interface(h, 0); rc != 0) {
      libusb_close(h);
      result = tl::unexpected(usb_error(rc, "claim interface 0"));
      continue;
    }
    result = std::unique_ptr<UsbTransport>(std::make_unique<LibusbTransport>(h, std::move(d)));
    break;
  }
  libusb_free_device_list(list, 1);
  return result;
}

UsbOpener libusb_opener(const UsbSelector& selector) {
  return [selector] { return open_libusb_transport(selector); };
}

UsbResult<std::vector<UsbDeviceDescription>> list_usb_devices() {
  auto* ctx = context();
  if (!ctx) return usb_fail(UsbErrc::io, "libusb_init failed");
  libusb_device** list = nullptr;
  const auto n = libusb_get_device_list(ctx, &list);
  if (n < 0) return tl::unexpected(usb_error(static_cast<int>(n), "list devices"));
  std::vector<UsbDeviceDescription> out;
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor dd{};
    if (libusb_get_device_descriptor(list[i], &dd) != 0) continue;
    auto d = describe(list[i], dd);
    libusb_device_handle* h = nullptr;
    if (int rc = libusb_open(list[i], &h); rc == 0) {
      d.serial = read_serial(h, dd.iSerialNumber);
      libusb_close(h);
    } else {
      d.access_problem = libusb_error_name(rc);
    }
    out.push_back(std::move(d));
  }
  libusb_free_device_list(list, 1);
  return out;
}

}  // namespace ramanbench::instruments
