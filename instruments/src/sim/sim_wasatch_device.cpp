// Simulated Wasatch spectrometer: the vendor control transfers of its own table
// (sim_wasatch_unit.hpp, from Wasatch.PY), the EEPROM pages of its unit, acquire + bulk frames
// (2048-pixel FX2 split), a built-in laser with PWM, interlock, watchdog, TEC, detector gain and
// offset, the trigger source, and the Series-XS behaviour.
#include <algorithm>
#include <cmath>

#include "ramanbench/instruments/sim_spectro_device.hpp"

namespace ramanbench::instruments {
namespace {

namespace sw = sim_wasatch;

UsbDeviceDescription wasatch_description(const sw::Unit& u) {
  UsbDeviceDescription d;
  d.vendor_id = sw::k_vendor;
  d.product_id = u.product_id;
  d.serial = u.fields().serial_number;
  d.speed_mbps = 480;
  d.endpoints = {{0x82, 512}, {0x86, 512}};
  return d;
}

std::vector<std::uint8_t> le(std::uint64_t v, int n) {
  std::vector<std::uint8_t> out;
  for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  return out;
}

// FX2 firmware reads a data stage only for these opcodes (FeatureIdentificationDevice.py
// sends them an 8-byte buffer); every other FX2 command has none.
bool fx2_takes_data_stage(std::uint8_t request) {
  switch (request) {
    case sw::op::set_trigger_source:
    case sw::op::set_high_gain:
    case sw::op::set_mod_period_us:
    case sw::op::set_mod_width_us:
    case sw::op::set_mod_delay_us:
    case sw::op::set_mod_duration: return true;
    default: return false;
  }
}

bool is_modulation(std::uint8_t request) {
  return request == sw::op::set_mod_period_us || request == sw::op::set_mod_width_us ||
         request == sw::op::set_mod_delay_us || request == sw::op::set_mod_duration;
}

}  // namespace

SimWasatchDevice::SimWasatchDevice(sw::Unit unit, SimScene scene, std::shared_ptr<SimSpectroClock> clock)
    : SimUsbDevice(wasatch_description(unit), std::move(clock), "Wasatch Photonics", unit.fields().model),
      unit_(std::move(unit)),
      fields_(unit_.fields()),
      xs_(unit_.xs()),
      scene_(std::move(scene)),
      watchdog_s_(fields_.laser_watchdog_sec),
      external_trigger_(fields_.startup_triggering_scheme != 0) {
  wavelengths_nm_.resize(fields_.active_pixels_horizontal);
  for (std::size_t i = 0; i < wavelengths_nm_.size(); ++i) {
    const double x = static_cast<double>(i);
    double v = 0;
    for (int k = 4; k >= 0; --k) v = v * x + static_cast<double>(fields_.wavecal[static_cast<std::size_t>(k)]);
    wavelengths_nm_[i] = v;
  }
  scene_.detector.max_count = 0xFFFE;  // 0xFFFF marks area-scan frame starts
  scene_.detector.bias_counts = 800;
  last_command_ = clock_->now();
}

void SimWasatchDevice::set_interlock_closed(bool closed) {
  std::lock_guard lock(mutex_);
  interlock_closed_ = closed;
}
bool SimWasatchDevice::laser_firing() {
  std::lock_guard lock(mutex_);
  check_watchdog_locked();
  return laser_enabled_ && interlock_closed_;
}
std::uint32_t SimWasatchDevice::integration_ms() {
  std::lock_guard lock(mutex_);
  return integration_ms_;
}
double SimWasatchDevice::emitted_power_mw() {
  std::lock_guard lock(mutex_);
  check_watchdog_locked();
  return power_locked();
}
void SimWasatchDevice::set_drop_laser_commands(int n) {
  std::lock_guard lock(mutex_);
  drop_laser_commands_ = n;
}
void SimWasatchDevice::set_external_trigger(bool external) {
  std::lock_guard lock(mutex_);
  external_trigger_ = external;
}
bool SimWasatchDevice::locked_up() {
  std::lock_guard lock(mutex_);
  return locked_up_;
}
float SimWasatchDevice::detector_gain() {
  std::lock_guard lock(mutex_);
  return sw::gain_from_wire(gain_wire_);
}
std::int16_t SimWasatchDevice::detector_offset() {
  std::lock_guard lock(mutex_);
  return offset_;
}
std::uint64_t SimWasatchDevice::modulation_period_us() {
  std::lock_guard lock(mutex_);
  return period_us_;
}
std::vector<std::uint8_t> SimWasatchDevice::eeprom_dump() {
  std::lock_guard lock(mutex_);
  return sw::dump(unit_);
}

double SimWasatchDevice::power_locked() const {
  if (!laser_enabled_ || !interlock_closed_) return 0;
  const double duty =
      modulation_ && period_us_ > 0 ? static_cast<double>(width_us_) / static_cast<double>(period_us_) : 1.0;
  return static_cast<double>(fields_.max_laser_power_mW) * std::min(1.0, duty);
}

double SimWasatchDevice::temperature_locked() const {
  if (!tec_on_) return scene_.temperature_c;
  // The TEC holds the set-point the DAC value stands for (the inverse of degC_to_dac, linear).
  const auto& c = fields_.degC_to_dac;
  return c[1] != 0 ? (tec_dac_ - static_cast<double>(c[0])) / static_cast<double>(c[1]) : scene_.temperature_c;
}

void SimWasatchDevice::check_watchdog_locked() {
  // The laser turns itself off when the host has been silent for the watchdog period.
  const auto silent = clock_->now() - last_command_;
  if (laser_enabled_ && watchdog_s_ > 0 && silent > std::chrono::seconds(watchdog_s_)) laser_enabled_ = false;
}

UsbResult<std::vector<std::uint8_t>> SimWasatchDevice::on_vendor_control(const ControlSetup& s,
                                                                         std::span<const std::uint8_t> out,
                                                                         std::size_t in_length) {
  if (locked_up_) return usb_fail(UsbErrc::timeout, "the unit is locked up (power-cycle it)");
  check_watchdog_locked();
  last_command_ = clock_->now();
  if ((s.request_type & 0x80) == 0) return on_out(s, out);
  auto r = on_in(s);
  if (r && r->size() > in_length) r->resize(in_length);
  return r;
}

UsbResult<std::vector<std::uint8_t>> SimWasatchDevice::on_out(const ControlSetup& s,
                                                              std::span<const std::uint8_t> out) {
  if (unit_.arm()) {
    if (out.size() != 8) return usb_fail(UsbErrc::stall, "ARM OUT transfers carry 8 bytes");
  } else if (fx2_takes_data_stage(s.request) && out.size() != 8) {
    // Wasatch.PY: a laser command with a wrong data stage locks the unit up until a power cycle.
    if (is_modulation(s.request)) {
      locked_up_ = true;
      return usb_fail(UsbErrc::timeout, "laser modulation command without its 8-byte data stage: the unit locked up");
    }
    return usb_fail(UsbErrc::stall, "this FX2 command carries an 8-byte data stage");
  }
  const std::uint64_t arg40 = s.value | (static_cast<std::uint64_t>(s.index) << 16) |
                              (out.empty() ? 0 : static_cast<std::uint64_t>(out[0]) << 32);
  const std::vector<std::uint8_t> ok;
  switch (s.request) {
    case sw::op::set_integration_ms: {
      const std::uint32_t ms = s.value | (static_cast<std::uint32_t>(s.index & 0xFF) << 16);
      integration_changed_ = integration_changed_ || ms != integration_ms_;
      integration_ms_ = ms;
      return ok;
    }
    case sw::op::set_laser_enable:
      if (drop_laser_commands_ > 0) {
        --drop_laser_commands_;  // the packet was lost on the way
        return ok;
      }
      laser_enabled_ = s.value != 0;
      return ok;
    case sw::op::set_mod_enable: modulation_ = s.value != 0; return ok;
    case sw::op::set_mod_period_us: period_us_ = arg40; return ok;
    case sw::op::set_mod_width_us: width_us_ = arg40; return ok;
    case sw::op::set_mod_delay_us:
    case sw::op::set_mod_duration:
    case sw::op::set_high_gain: return ok;
    case sw::op::set_tec_enable: tec_on_ = s.value != 0; return ok;
    case sw::op::set_tec_setpoint: tec_dac_ = static_cast<std::uint16_t>(s.value & 0xFFF); return ok;
    case sw::op::set_detector_gain: gain_wire_ = s.value; return ok;
    case sw::op::set_detector_offset: offset_ = static_cast<std::int16_t>(s.value); return ok;
    case sw::op::set_trigger_source: external_trigger_ = (s.value & 0xFF) != 0; return ok;
    case sw::op::upper:
      if (s.value == sw::op::upper_set_watchdog) {
        watchdog_s_ = s.index;
        return ok;
      }
      return usb_fail(UsbErrc::stall, "unknown second-tier OUT");
    case sw::op::acquire: {
      if (external_trigger_) return ok;  // waits for a trigger pulse that never comes
      auto frame = render_frame();
      if (apply_frame_faults(frame, false)) {
        // A Series-XS sensor discards up to 7 frames after an integration change before the
        // first good one (Wasatch.PY allows 8 x T + 520 ms for it); others deliver after T.
        const int exposures = xs_ && integration_changed_ ? 8 : 1;
        integration_changed_ = false;
        const SimTime ready = clock_->now() + std::chrono::milliseconds(std::int64_t{integration_ms_} * exposures);
        if (frame.size() == 4096 && !unit_.arm()) {
          // FX2 with 2048 px: two 2048-byte halves, first from 0x82, then from 0x86.
          queue_in(0x82, {frame.begin(), frame.begin() + 2048}, ready);
          queue_in(0x86, {frame.begin() + 2048, frame.end()}, ready);
        } else {
          queue_in(0x82, std::move(frame), ready);
        }
      }
      return ok;
    }
    default: return usb_fail(UsbErrc::stall, "unknown OUT opcode");
  }
}

UsbResult<std::vector<std::uint8_t>> SimWasatchDevice::on_in(const ControlSetup& s) {
  switch (s.request) {
    case sw::op::get_integration_ms: return le(integration_ms_, 3);
    case sw::op::get_laser_enable:
      // Series-XS: the read-back is not reliable (Wasatch.PY does not use it); this unit
      // answers 0 whatever the laser does.
      return std::vector<std::uint8_t>{static_cast<std::uint8_t>(laser_enabled_ && !xs_ ? 1 : 0)};
    case sw::op::can_laser_fire: return std::vector<std::uint8_t>{static_cast<std::uint8_t>(interlock_closed_ ? 1 : 0)};
    case sw::op::get_detector_temp: {
      const auto& c = fields_.adc_to_degC;
      const double t = temperature_locked();
      const double raw = c[1] != 0 ? (t - static_cast<double>(c[0])) / static_cast<double>(c[1]) : 0.0;
      const auto adc = static_cast<std::uint16_t>(std::clamp(raw, 0.0, 4095.0));
      return std::vector<std::uint8_t>{static_cast<std::uint8_t>(adc >> 8),
                                       static_cast<std::uint8_t>(adc & 0xFF)};  // MSB first
    }
    case sw::op::get_detector_gain:  // read LSB-MSB, though it is sent MSB-LSB
      return std::vector<std::uint8_t>{static_cast<std::uint8_t>(gain_wire_ & 0xFF),
                                       static_cast<std::uint8_t>(gain_wire_ >> 8)};
    case sw::op::get_detector_offset: return le(static_cast<std::uint16_t>(offset_), 2);
    case sw::op::get_trigger_source:
      return std::vector<std::uint8_t>{static_cast<std::uint8_t>(external_trigger_ ? 1 : 0)};
    case sw::op::get_firmware: return std::vector<std::uint8_t>{11, 0, 0, 10};
    case sw::op::get_fpga: return std::vector<std::uint8_t>{'0', '0', '2', '-', '0', '0', '8'};
    case sw::op::upper:
      if (s.value == sw::op::upper_read_eeprom && s.index < unit_.pages.size())
        return std::vector<std::uint8_t>(unit_.pages[s.index].begin(), unit_.pages[s.index].end());
      if (s.value == sw::op::upper_laser_firing)
        return std::vector<std::uint8_t>{static_cast<std::uint8_t>(laser_enabled_ && interlock_closed_ ? 1 : 0)};
      if (s.value == sw::op::upper_get_watchdog)
        return std::vector<std::uint8_t>{static_cast<std::uint8_t>(watchdog_s_ >> 8),
                                         static_cast<std::uint8_t>(watchdog_s_ & 0xFF)};
      return usb_fail(UsbErrc::stall, "unknown second-tier IN");
    default: return usb_fail(UsbErrc::stall, "unknown IN opcode");
  }
}

UsbResult<void> SimWasatchDevice::on_bulk_out(std::uint8_t, std::span<const std::uint8_t>) {
  return usb_fail(UsbErrc::stall, "Wasatch devices take no bulk OUT");
}

std::vector<std::uint8_t> SimWasatchDevice::render_frame() {
  const double emitted = power_locked();
  LaserIllumination laser{emitted > 0, emitted, static_cast<double>(fields_.excitation_nm)};
  if (scene_.laser) laser = scene_.laser();
  const auto signal = expected_signal_e_per_ms(scene_.sample, laser, wavelengths_nm_, scene_.detector.material);
  const auto px = faults_.pixel_count_override.value_or(fields_.active_pixels_horizontal);
  std::vector<std::uint16_t> counts(px);
  ExposureParams p;
  p.integration_ms = integration_ms_;
  p.temperature_c = temperature_locked();
  p.clamp_max = 0xFFFE;
  render_exposure(signal, scene_.detector, p, rng_, counts);
  std::vector<std::uint8_t> frame(px * 2);
  for (std::size_t i = 0; i < px; ++i) {
    frame[2 * i] = static_cast<std::uint8_t>(counts[i] & 0xFF);
    frame[2 * i + 1] = static_cast<std::uint8_t>(counts[i] >> 8);
  }
  return frame;
}

}  // namespace ramanbench::instruments
