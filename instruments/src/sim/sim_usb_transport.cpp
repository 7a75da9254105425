// The in-process UsbTransport over a simulated device: waits on the simulator's clock for a
// pending frame (instantly on a manual clock), times out when nothing will come.
#include <algorithm>
#include <cstring>

#include "ramanbench/instruments/sim_spectro_device.hpp"

namespace ramanbench::instruments {
namespace {

class SimTransport final : public UsbTransport {
 public:
  explicit SimTransport(std::shared_ptr<SimUsbDevice> device) : device_(std::move(device)) {}

  UsbResult<std::size_t> control_out(const ControlSetup& setup, std::span<const std::uint8_t> data,
                                     UsbTimeout /*timeout*/) override {
    auto r = device_->control(setup, data, 0);
    if (!r) return tl::unexpected(r.error());
    return data.size();
  }
  UsbResult<std::size_t> control_in(const ControlSetup& setup, std::span<std::uint8_t> buffer,
                                    UsbTimeout /*timeout*/) override {
    auto r = device_->control(setup, {}, buffer.size());
    if (!r) return tl::unexpected(r.error());
    const auto n = std::min(buffer.size(), r->size());
    std::memcpy(buffer.data(), r->data(), n);
    return n;
  }
  UsbResult<std::size_t> bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data,
                                  UsbTimeout /*timeout*/) override {
    auto r = device_->bulk_out(endpoint, data);
    if (!r) return tl::unexpected(r.error());
    return data.size();
  }
  UsbResult<std::size_t> bulk_in(std::uint8_t endpoint, std::span<std::uint8_t> buffer, UsbTimeout timeout) override {
    auto& clock = device_->clock();
    const SimTime deadline = clock.now() + std::chrono::duration_cast<SimTime>(timeout);
    for (;;) {
      auto r = device_->bulk_in(endpoint, buffer.size());
      switch (r.status) {
        case SimBulkIn::Status::data: std::memcpy(buffer.data(), r.bytes.data(), r.bytes.size()); return r.bytes.size();
        case SimBulkIn::Status::pending:
          if (r.ready_at > deadline) {
            clock.sleep_until(deadline);
            return usb_fail(UsbErrc::timeout, "bulk in 0x" + hex(endpoint));
          }
          clock.sleep_until(r.ready_at);
          continue;
        case SimBulkIn::Status::empty:
          clock.sleep_until(deadline);
          return usb_fail(UsbErrc::timeout, "bulk in 0x" + hex(endpoint));
        case SimBulkIn::Status::stall: return usb_fail(UsbErrc::stall, "bulk in 0x" + hex(endpoint));
        case SimBulkIn::Status::overflow: return usb_fail(UsbErrc::overflow, "bulk in 0x" + hex(endpoint));
        case SimBulkIn::Status::no_device: return usb_fail(UsbErrc::no_device, "unplugged");
      }
    }
  }
  [[nodiscard]] const UsbDeviceDescription& description() const override { return device_->description(); }

 private:
  static std::string hex(std::uint8_t v) {
    static constexpr char k[] = "0123456789abcdef";
    return {k[v >> 4], k[v & 15]};
  }
  std::shared_ptr<SimUsbDevice> device_;
};

}  // namespace

std::unique_ptr<UsbTransport> make_sim_transport(std::shared_ptr<SimUsbDevice> device) {
  return std::make_unique<SimTransport>(std::move(device));
}

UsbOpener sim_opener(std::shared_ptr<SimUsbDevice> device) {
  return [device]() -> UsbResult<std::unique_ptr<UsbTransport>> {
    if (device->unplugged()) return usb_fail(UsbErrc::not_found, "simulated device is unplugged");
    return make_sim_transport(device);
  };
}

}  // namespace ramanbench::instruments
