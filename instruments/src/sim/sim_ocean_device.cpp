// Simulated Ocean legacy-protocol spectrometer: the opcodes and byte layouts of its own table
// (sim_ocean_unit.hpp), the EEPROM slots of its unit, frames rendered from the scene's physics.
#include <cmath>
#include <algorithm>

#include "ramanbench/instruments/sim_spectro_device.hpp"

namespace ramanbench::instruments {
namespace {

namespace so = sim_ocean;

UsbDeviceDescription ocean_description(const so::Unit& u) {
  UsbDeviceDescription d;
  d.vendor_id = so::k_vendor;
  d.product_id = u.variant->product_id;
  d.serial = u.text(0);
  d.speed_mbps = u.full_speed ? 12 : 480;
  const std::uint16_t mps = u.full_speed ? 64 : 512;
  d.endpoints = {{so::k_ep_out, mps}, {so::k_ep_low_speed_in, mps}, {so::k_ep_high_speed_in, mps}};
  if (u.variant->alt_first_bytes > 0) d.endpoints.push_back({so::k_ep_high_speed_alt, mps});
  return d;
}

}  // namespace

SimOceanDevice::SimOceanDevice(so::Unit unit, SimScene scene, std::shared_ptr<SimSpectroClock> clock)
    : SimUsbDevice(ocean_description(unit), std::move(clock), "Ocean Optics", std::string(unit.variant->product)),
      unit_(std::move(unit)),
      scene_(std::move(scene)) {
  const auto c = unit_.wavelength_coeffs();
  wavelengths_nm_.resize(unit_.variant->pixels);
  for (std::size_t i = 0; i < wavelengths_nm_.size(); ++i) {
    const double x = static_cast<double>(i);
    wavelengths_nm_[i] = c[0] + x * (c[1] + x * (c[2] + x * c[3]));
  }
  scene_.detector.max_count = 65535;
}

std::vector<double> SimOceanDevice::wavelength_coeffs() const {
  const auto c = unit_.wavelength_coeffs();
  return {c.begin(), c.end()};
}

std::chrono::microseconds SimOceanDevice::integration() const { return std::chrono::microseconds(integration_us_); }

void SimOceanDevice::set_slot(int slot, std::string text) {
  std::lock_guard lock(mutex_);
  unit_.set_text(slot, text);
}

std::vector<std::uint8_t> SimOceanDevice::eeprom_dump() {
  std::lock_guard lock(mutex_);
  return so::dump(unit_);
}

UsbResult<std::vector<std::uint8_t>> SimOceanDevice::on_vendor_control(const ControlSetup&,
                                                                       std::span<const std::uint8_t>, std::size_t) {
  return usb_fail(UsbErrc::stall, "OOI devices take no vendor control requests");
}

UsbResult<void> SimOceanDevice::on_bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data) {
  if (endpoint != so::k_ep_out || data.empty()) return usb_fail(UsbErrc::stall, "bulk out on a wrong endpoint");
  const SimTime now = clock_->now();
  switch (data[0]) {
    case so::k_init: clear_in_queues(); return {};
    case so::k_integration: {
      if (data.size() < 5) return {};  // the firmware ignores a truncated command
      std::uint32_t v = 0;
      for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(data[static_cast<std::size_t>(1 + i)]) << (8 * i);
      integration_us_ = v;
      return {};
    }
    case so::k_trigger_mode: return {};
    case so::k_get_info: {
      if (data.size() < 2) return {};
      auto r = so::slot_reply(unit_, data[1]);
      if (data[1] == 1 && faults_.eeprom_text_garbage) {
        const char bad[] = "12x.5";
        std::fill(r.begin() + 2, r.end(), std::uint8_t{0});
        std::copy(bad, bad + 5, r.begin() + 2);
      }
      queue_in(so::k_ep_low_speed_in, {r.begin(), r.end()}, now);
      return {};
    }
    case so::k_status: {
      std::vector<std::uint8_t> reply(16, 0);
      const auto px = faults_.pixel_count_override.value_or(unit_.variant->pixels);
      reply[0] = static_cast<std::uint8_t>(px & 0xFF);
      reply[1] = static_cast<std::uint8_t>(px >> 8);
      for (int i = 0; i < 4; ++i)
        reply[static_cast<std::size_t>(2 + i)] = static_cast<std::uint8_t>(integration_us_ >> (8 * i));
      reply[14] = unit_.full_speed ? 0x00 : 0x80;  // the link speed
      queue_in(so::k_ep_low_speed_in, std::move(reply), now);
      return {};
    }
    case so::k_request_spectrum: {
      const double t_ms = static_cast<double>(integration_us_) / 1000.0;
      auto frame = render_frame(t_ms);
      if (!apply_frame_faults(frame, true)) return {};
      const SimTime ready = now + std::chrono::duration_cast<SimTime>(std::chrono::duration<double, std::milli>(t_ms));
      const std::size_t alt = unit_.variant->alt_first_bytes;
      if (unit_.full_speed) {
        queue_in(so::k_ep_low_speed_in, std::move(frame), ready);
      } else if (alt > 0) {
        const auto first = std::min(frame.size(), alt);
        queue_in(so::k_ep_high_speed_alt, {frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(first)}, ready);
        queue_in(so::k_ep_high_speed_in, {frame.begin() + static_cast<std::ptrdiff_t>(first), frame.end()}, ready);
      } else {
        queue_in(so::k_ep_high_speed_in, std::move(frame), ready);
      }
      return {};
    }
    default: return {};  // unknown opcodes are ignored, as the firmware does
  }
}

std::vector<std::uint8_t> SimOceanDevice::render_frame(double integration_ms) {
  const LaserIllumination laser = scene_.laser ? scene_.laser() : LaserIllumination{};
  if (!cache_valid_ || laser.emitting != cached_for_.emitting || laser.power_mw != cached_for_.power_mw ||
      laser.wavelength_nm != cached_for_.wavelength_nm) {
    signal_cache_ = expected_signal_e_per_ms(scene_.sample, laser, wavelengths_nm_, scene_.detector.material);
    cached_for_ = laser;
    cache_valid_ = true;
  }
  const auto px = faults_.pixel_count_override.value_or(unit_.variant->pixels);
  std::vector<std::uint16_t> counts(px);
  ExposureParams p;
  p.integration_ms = integration_ms;
  p.temperature_c = scene_.temperature_c;
  p.masked = unit_.variant->optical_black;
  p.clamp_max = 65535;
  render_exposure(signal_cache_, scene_.detector, p, rng_, counts);
  std::vector<std::uint8_t> frame(px * 2 + 1);
  for (std::size_t i = 0; i < px; ++i) {
    frame[2 * i] = static_cast<std::uint8_t>(counts[i] & 0xFF);
    frame[2 * i + 1] = static_cast<std::uint8_t>(counts[i] >> 8);
  }
  frame.back() = so::k_sync;
  return frame;
}

}  // namespace ramanbench::instruments
