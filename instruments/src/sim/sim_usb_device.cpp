// The simulated-USB-device base: descriptors, standard requests (string descriptors),
// fault injection, time-stamped bulk IN queues; and the simulator clocks.
#include <algorithm>
#include <thread>

#include "ramanbench/instruments/sim_spectro_device.hpp"

namespace ramanbench::instruments {
namespace {

class SteadySimClock final : public SimSpectroClock {
 public:
  [[nodiscard]] SimTime now() const override {
    return std::chrono::duration_cast<SimTime>(std::chrono::steady_clock::now().time_since_epoch());
  }
  void sleep_until(SimTime t) override {
    std::this_thread::sleep_until(
        std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(t)));
  }
};

void push16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x & 0xFF));
  v.push_back(static_cast<std::uint8_t>(x >> 8));
}

std::vector<std::uint8_t> string_descriptor(const std::string& s, std::size_t max_len) {
  std::vector<std::uint8_t> d{0, 3};
  for (char c : s) push16(d, static_cast<std::uint16_t>(static_cast<unsigned char>(c)));
  d[0] = static_cast<std::uint8_t>(d.size());
  if (d.size() > max_len) d.resize(max_len);
  return d;
}

}  // namespace

std::shared_ptr<SimSpectroClock> make_steady_sim_clock() { return std::make_shared<SteadySimClock>(); }

void ManualSimClock::sleep_until(SimTime t) {
  std::int64_t cur = now_ns_.load();
  while (cur < t.count() && !now_ns_.compare_exchange_weak(cur, t.count())) {}
}

SimUsbDevice::SimUsbDevice(UsbDeviceDescription description, std::shared_ptr<SimSpectroClock> clock,
                           std::string manufacturer, std::string product)
    : clock_(std::move(clock)),
      description_(std::move(description)),
      manufacturer_(std::move(manufacturer)),
      product_(std::move(product)) {}

std::vector<std::uint8_t> SimUsbDevice::descriptors() const {
  std::vector<std::uint8_t> d{18, 1};
  push16(d, 0x0200);                          // bcdUSB
  d.insert(d.end(), {0xFF, 0x00, 0x00, 64});  // vendor class, EP0 64 bytes
  push16(d, description_.vendor_id);
  push16(d, description_.product_id);
  push16(d, 0x0100);
  d.insert(d.end(), {1, 2, 3, 1});  // iManufacturer, iProduct, iSerial, one configuration
  const auto n_ep = description_.endpoints.size();
  const auto total = static_cast<std::uint16_t>(9 + 9 + 7 * n_ep);
  d.insert(d.end(), {9, 2});
  push16(d, total);
  d.insert(d.end(), {1, 1, 0, 0x80, 50});
  d.insert(d.end(), {9, 4, 0, 0, static_cast<std::uint8_t>(n_ep), 0xFF, 0, 0, 0});
  for (const auto& ep : description_.endpoints) {
    d.insert(d.end(), {7, 5, ep.address, 2});  // bulk
    push16(d, ep.max_packet_size);
    d.push_back(0);
  }
  return d;
}

UsbResult<std::vector<std::uint8_t>> SimUsbDevice::control(const ControlSetup& setup, std::span<const std::uint8_t> out,
                                                           std::size_t in_length) {
  if (unplugged_) return usb_fail(UsbErrc::no_device, "unplugged");
  std::lock_guard lock(mutex_);
  if (faults_.stall_next_controls > 0) {
    --faults_.stall_next_controls;
    return usb_fail(UsbErrc::stall, "injected stall");
  }
  // Standard GET_DESCRIPTOR (string) requests, as libusb sends for the serial number.
  if (setup.request_type == 0x80 && setup.request == 6) {
    const auto type = static_cast<std::uint8_t>(setup.value >> 8);
    const auto index = static_cast<std::uint8_t>(setup.value & 0xFF);
    if (type == 1) {
      auto d = descriptors();
      d.resize(std::min<std::size_t>(18, in_length));
      return d;
    }
    if (type == 3) {
      if (index == 0) return std::vector<std::uint8_t>{4, 3, 0x09, 0x04};
      if (index == 1) return string_descriptor(manufacturer_, in_length);
      if (index == 2) return string_descriptor(product_, in_length);
      if (index == 3) return string_descriptor(description_.serial, in_length);
    }
    return usb_fail(UsbErrc::stall, "unknown descriptor");
  }
  if ((setup.request_type & 0x60) != 0x40) return usb_fail(UsbErrc::stall, "unsupported standard request");
  if ((setup.request_type & 0x80) == 0) {
    std::vector<std::uint8_t> entry{setup.request, static_cast<std::uint8_t>(setup.value & 0xFF),
                                    static_cast<std::uint8_t>(setup.value >> 8)};
    command_log_.push_back(std::move(entry));
  }
  return on_vendor_control(setup, out, in_length);
}

UsbResult<void> SimUsbDevice::bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data) {
  if (unplugged_) return usb_fail(UsbErrc::no_device, "unplugged");
  std::lock_guard lock(mutex_);
  command_log_.emplace_back(data.begin(), data.end());
  return on_bulk_out(endpoint, data);
}

SimBulkIn SimUsbDevice::bulk_in(std::uint8_t endpoint, std::size_t max_length) {
  SimBulkIn r;
  if (unplugged_) {
    r.status = SimBulkIn::Status::no_device;
    return r;
  }
  std::lock_guard lock(mutex_);
  if (faults_.stall_next_bulk_ins > 0) {
    --faults_.stall_next_bulk_ins;
    r.status = SimBulkIn::Status::stall;
    return r;
  }
  auto it = in_queues_.find(endpoint);
  if (it == in_queues_.end() || it->second.empty()) return r;
  auto& front = it->second.front();
  const SimTime now = clock_->now();
  if (front.ready_at > now) {
    r.status = SimBulkIn::Status::pending;
    r.ready_at = front.ready_at;
    return r;
  }
  // A device sends whole packets: a host buffer that is not a multiple of wMaxPacketSize and
  // smaller than what is waiting overflows (the pitfall of docs/protocols.md, "USB packet sizes").
  std::uint16_t mps = 512;
  for (const auto& ep : description_.endpoints)
    if (ep.address == endpoint) mps = ep.max_packet_size;
  if (front.bytes.size() > max_length && max_length % mps != 0) {
    it->second.pop_front();
    r.status = SimBulkIn::Status::overflow;
    return r;
  }
  const auto n = std::min(max_length, front.bytes.size());
  r.bytes.assign(front.bytes.begin(), front.bytes.begin() + static_cast<std::ptrdiff_t>(n));
  if (n == front.bytes.size()) {
    it->second.pop_front();
  } else {
    front.bytes.erase(front.bytes.begin(), front.bytes.begin() + static_cast<std::ptrdiff_t>(n));
  }
  r.status = SimBulkIn::Status::data;
  return r;
}

bool SimUsbDevice::has_pending_in(std::uint8_t endpoint) {
  std::lock_guard lock(mutex_);
  auto it = in_queues_.find(endpoint);
  return it != in_queues_.end() && !it->second.empty();
}

void SimUsbDevice::set_unplugged(bool unplugged) {
  unplugged_ = unplugged;
  std::lock_guard lock(mutex_);
  in_queues_.clear();  // a replugged device has lost whatever it was about to send
}

std::vector<std::vector<std::uint8_t>> SimUsbDevice::take_command_log() {
  std::lock_guard lock(mutex_);
  return std::exchange(command_log_, {});
}

void SimUsbDevice::queue_in(std::uint8_t endpoint, std::vector<std::uint8_t> bytes, SimTime ready_at) {
  in_queues_[endpoint].push_back({std::move(bytes), ready_at});
}

bool SimUsbDevice::apply_frame_faults(std::vector<std::uint8_t>& frame, bool has_sync) {
  if (faults_.drop_next_frames > 0) {
    --faults_.drop_next_frames;
    return false;
  }
  if (faults_.short_next_frames > 0) {
    --faults_.short_next_frames;
    frame.resize(frame.size() / 2);
  } else if (has_sync && faults_.bad_sync_next_frames > 0) {
    --faults_.bad_sync_next_frames;
    frame.back() = 0x00;
  }
  ++frames_sent_;
  return true;
}

}  // namespace ramanbench::instruments
