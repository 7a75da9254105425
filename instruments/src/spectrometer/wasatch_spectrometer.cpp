// The Wasatch driver: at connect the EEPROM pages, then a known state as Wasatch.PY's
// _post_connect sets it (laser off, TEC set-point and on, detector gain and offset, internal
// trigger, integration); integration (24-bit ms), acquire 0xAD + bulk read (2048-pixel FX2
// split) with the Series-XS timeout, throwaway after a change, TEC/temperature.
#include <algorithm>
#include <cmath>

#include "spectrometer/wasatch_spectrometer_impl.hpp"

namespace ramanbench::instruments {

WasatchSpectrometer::WasatchSpectrometer(const WasatchModel& model, UsbOpener opener)
    : model_(model), opener_(std::move(opener)) {
  identity_.vendor = "Wasatch Photonics";
  identity_.vendor_id = k_wasatch_vendor_id;
  identity_.product_id = model.product_id;
}

Result<void> WasatchSpectrometer::out(std::uint8_t request, std::uint16_t value, std::uint16_t index) {
  // ARM: an 8-byte zero payload on every OUT; FX2: no data stage (FeatureIdentificationDevice
  // _send_code's default).
  std::vector<std::uint8_t> payload;
  if (model_.arm) payload.assign(8, 0);
  return send(request, value, index, payload);
}

Result<void> WasatchSpectrometer::out_with_buffer(std::uint8_t request, std::uint16_t value, std::uint16_t index,
                                                  std::uint8_t byte0) {
  // The commands Wasatch.PY always sends with an 8-byte buffer, on FX2 too: the trigger source
  // and the 40-bit laser-modulation values (bits 32-39 in byte 0). A wrong data stage on the
  // laser commands can lock an FX2 unit until it is power-cycled.
  std::vector<std::uint8_t> payload(8, 0);
  payload[0] = byte0;
  return send(request, value, index, payload);
}

Result<void> WasatchSpectrometer::send(std::uint8_t request, std::uint16_t value, std::uint16_t index,
                                       std::span<const std::uint8_t> payload) {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected");
  auto r = usb_->control_out({k_wasatch_out, request, value, index}, payload, UsbTimeout(1000));
  if (!r) return tl::unexpected(to_error(r.error(), identity_.model + " control " + detail::hex_byte(request)));
  return {};
}

Result<std::vector<std::uint8_t>> WasatchSpectrometer::in(std::uint8_t request, std::uint16_t value,
                                                          std::uint16_t index, std::size_t length) {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected");
  std::vector<std::uint8_t> buf(length);
  auto r = usb_->control_in({k_wasatch_in, request, value, index}, buf, UsbTimeout(1000));
  if (!r) return tl::unexpected(to_error(r.error(), identity_.model + " control " + detail::hex_byte(request)));
  buf.resize(*r);
  return buf;
}

Result<void> WasatchSpectrometer::connect() {
  auto t = opener_();
  if (!t) return tl::unexpected(to_error(t.error(), "open wasatch spectrometer"));
  usb_ = std::move(*t);
  if (auto fw = in(wasatch_op::firmware_revision, 0, 0, 4); fw && fw->size() == 4) {
    identity_.firmware = std::to_string((*fw)[3]) + "." + std::to_string((*fw)[2]) + "." + std::to_string((*fw)[1]) +
                         "." + std::to_string((*fw)[0]);
  }
  if (auto fpga = in(wasatch_op::fpga_revision, 0, 0, 7); fpga)
    identity_.firmware += " FPGA " + std::string(fpga->begin(), fpga->end());
  WasatchPages pages{};
  for (std::uint16_t p = 0; p < k_wasatch_pages; ++p) {
    auto page = in(wasatch_op::second_tier, wasatch_op::read_eeprom, p, k_wasatch_page_bytes);
    if (!page) return tl::unexpected(page.error());
    if (page->size() != k_wasatch_page_bytes)
      return fail(Errc::device,
                  "wasatch eeprom page " + std::to_string(p) + ": " + std::to_string(page->size()) + " bytes, not 64");
    std::copy(page->begin(), page->end(), pages[p].begin());
  }
  auto e = decode_wasatch_eeprom(pages);
  if (!e) return tl::unexpected(e.error());
  eeprom_ = *e;
  eeprom_pages_ = pages;
  series_xs_ = is_series_xs(model_, eeprom_);
  identity_.model = eeprom_.model;
  identity_.serial = eeprom_.serial;
  wavelength_coeffs_.assign(eeprom_.wavelength_coeffs.begin(), eeprom_.wavelength_coeffs.end());
  while (wavelength_coeffs_.size() > 1 && wavelength_coeffs_.back() == 0) wavelength_coeffs_.pop_back();
  return restore_known_state();
}

Result<void> WasatchSpectrometer::restore_known_state() {
  // A unit keeps what the last program set (another trigger source, gain, a laser left on):
  // every connect puts it back in a known state, in _post_connect's order.
  laser_.forget_power();
  if (eeprom_.has_laser)
    if (auto r = laser_.set_enabled(false); !r) return r;
  if (eeprom_.has_cooling && !series_xs_) {
    // The EEPROM's start-up set-point where it lies in the TEC range, else the range's middle.
    const double start = eeprom_.startup_temp_c;
    const double setpoint = start >= eeprom_.tec_min_c && start <= eeprom_.tec_max_c
                                ? start
                                : (eeprom_.tec_min_c + eeprom_.tec_max_c) / 2.0;
    if (auto r = set_cooler(true, setpoint); !r) return r;
  }
  if (eeprom_.has_detector_settings()) {
    if (auto r = out(wasatch_op::detector_gain, wasatch_gain_word(eeprom_.detector_gain)); !r) return r;
    if (auto r = out(wasatch_op::detector_offset, static_cast<std::uint16_t>(eeprom_.detector_offset)); !r) return r;
  }
  if (!model_.arm)  // ARM units have no trigger-source command (Wasatch.PY skips it there)
    if (auto r = out_with_buffer(wasatch_op::trigger_source, 0); !r) return r;
  const auto lim = integration_limits();
  if (first_connect_ && eeprom_.startup_integration_ms > 0)
    integration_ = Microseconds(std::int64_t{eeprom_.startup_integration_ms} * 1000);
  first_connect_ = false;
  integration_ = std::clamp(integration_, lim.min, lim.max - Microseconds(1));
  return apply_integration();
}

IntegrationLimits WasatchSpectrometer::integration_limits() const {
  return {Microseconds(std::int64_t{eeprom_.min_integration_ms} * 1000),
          Microseconds(std::int64_t{eeprom_.max_integration_ms} * 1000 + 1)};  // t < max: the EEPROM's max is allowed
}

std::optional<double> WasatchSpectrometer::excitation_nm() const {
  if (eeprom_.excitation_nm > 0) return eeprom_.excitation_nm;
  return std::nullopt;
}

Result<void> WasatchSpectrometer::apply_integration() {
  const auto ms = static_cast<std::uint32_t>(integration_.count() / 1000);
  if (auto r = out(wasatch_op::set_integration, static_cast<std::uint16_t>(ms & 0xFFFF),
                   static_cast<std::uint16_t>((ms >> 16) & 0xFF));
      !r)
    return r;
  ++generation_;
  return {};
}

Result<void> WasatchSpectrometer::set_integration(Microseconds t) {
  const auto lim = integration_limits();
  if (t < lim.min || t >= lim.max || t.count() % 1000 != 0)
    return fail(Errc::invalid_argument, identity_.model + ": integration " + std::to_string(t.count()) +
                                            " us must be whole ms in [" + std::to_string(eeprom_.min_integration_ms) +
                                            ", " + std::to_string(eeprom_.max_integration_ms) + "] ms");
  previous_integration_ = integration_;
  integration_ = t;
  return apply_integration();
}

Result<void> WasatchSpectrometer::set_averaging(int scans) { return detail::set_averaging(scans, averaging_); }

Result<std::vector<std::uint16_t>> WasatchSpectrometer::read_frame() {
  if (auto r = out(wasatch_op::acquire); !r) return tl::unexpected(r.error());
  const std::size_t px = eeprom_.active_pixels;
  // get_line's timeout, over the longer of this and the previous integration (a frame may have
  // started under the old one).
  const auto timeout = wasatch_frame_timeout(
      std::chrono::duration_cast<UsbTimeout>(std::max(integration_, previous_integration_)), series_xs_);
  std::vector<std::uint8_t> frame;
  auto read_part = [&](std::uint8_t ep, std::size_t bytes) {
    return detail::append_bulk_in(*usb_, ep, bytes, timeout, frame, identity_.model + " spectrum");
  };
  if (px == 2048 && !model_.arm) {
    if (auto r = read_part(0x82, 2048); !r) return tl::unexpected(r.error());
    if (auto r = read_part(0x86, 2048); !r) return tl::unexpected(r.error());
  } else {
    if (auto r = read_part(0x82, px * 2); !r) return tl::unexpected(r.error());
  }
  if (frame.size() != px * 2)
    return fail(Errc::device, identity_.model + " frame has " + std::to_string(frame.size()) +
                                  " bytes, the EEPROM says " + std::to_string(px) + " pixels");
  std::vector<std::uint16_t> v(px);
  for (std::size_t i = 0; i < px; ++i) v[i] = static_cast<std::uint16_t>(frame[2 * i] | (frame[2 * i + 1] << 8));
  return v;
}

Result<SpectrumFrame> WasatchSpectrometer::acquire(const AcquireOptions&, std::stop_token stop) {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected (reconnect first)");
  SpectrumFrame outf;
  outf.integration = integration_;
  outf.settings_generation = generation_;
  outf.counts.assign(eeprom_.active_pixels, 0.0);
  int errors = 0;
  int good = exposed_generation_ == generation_ ? 0 : -1;  // -1: the throwaway comes first
  while (good < averaging_) {
    if (stop.stop_requested()) return fail(Errc::cancelled, "acquisition cancelled");
    auto f = read_frame();
    if (!f) {
      if (f.error().code != Errc::device) return tl::unexpected(f.error());
      ++bad_frames_;
      log_.warn(identity_.model, "frame", f.error().message);
      // Drain what is left of a bad frame so the next read starts aligned.
      std::vector<std::uint8_t> junk(4096);
      for (std::uint8_t ep : {std::uint8_t{0x82}, std::uint8_t{0x86}})
        while (usb_->bulk_in(ep, junk, UsbTimeout(2))) {}
      if (++errors >= 3)
        return fail(Errc::device, identity_.model + ": 3 read errors in one acquisition: " + f.error().message);
      continue;
    }
    if (good >= 0) {
      for (std::size_t i = 0; i < f->size(); ++i) outf.counts[i] += (*f)[i];
      outf.raw = std::move(*f);
    }
    ++good;
  }
  exposed_generation_ = generation_;
  previous_integration_ = integration_;
  for (auto& c : outf.counts) c /= averaging_;
  outf.averaged = averaging_;
  outf.saturated_pixels = static_cast<std::size_t>(
      std::count_if(outf.raw.begin(), outf.raw.end(), [](std::uint16_t v) { return v >= 0xFFFE; }));
  if (averaging_ > 1) outf.processing.push_back("average(" + std::to_string(averaging_) + ")");
  outf.timestamp_utc = spectra::utc_now_iso8601();
  return outf;
}

Result<double> WasatchSpectrometer::detector_temperature_c() {
  auto r = in(wasatch_op::detector_temperature, 0, 0, 2);
  if (!r) return tl::unexpected(r.error());
  if (r->size() != 2) return fail(Errc::device, identity_.model + ": detector temperature reply is not 2 bytes");
  const double raw = ((*r)[0] << 8) | (*r)[1];  // big-endian
  const auto& c = eeprom_.adc_to_degc;
  return c[0] + raw * (c[1] + raw * c[2]);
}

Result<void> WasatchSpectrometer::set_cooler(bool on, std::optional<double> setpoint_c) {
  if (!eeprom_.has_cooling) return fail(Errc::unsupported, identity_.model + ": no detector cooler");
  if (setpoint_c) {
    if (*setpoint_c < eeprom_.tec_min_c || *setpoint_c > eeprom_.tec_max_c)
      return fail(Errc::invalid_argument, identity_.model + ": TEC set-point " + std::to_string(*setpoint_c) +
                                              " degC outside the EEPROM range " + std::to_string(eeprom_.tec_min_c) +
                                              ".." + std::to_string(eeprom_.tec_max_c));
    const auto& c = eeprom_.degc_to_dac;
    const double t = *setpoint_c;
    const double dac = std::clamp(std::round(c[0] + t * (c[1] + t * c[2])), 0.0, 4095.0);
    if (auto r = out(wasatch_op::tec_setpoint, static_cast<std::uint16_t>(dac)); !r) return r;
  }
  return out(wasatch_op::tec_enable, on ? 1 : 0);
}

Result<std::vector<std::uint8_t>> WasatchSpectrometer::eeprom_dump() {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected");
  std::vector<std::uint8_t> out;
  for (const auto& page : eeprom_pages_) out.insert(out.end(), page.begin(), page.end());
  return out;
}

Result<void> WasatchSpectrometer::reconnect() {
  usb_.reset();
  if (auto r = connect(); !r) {
    usb_.reset();
    return r;
  }
  return {};
}

Result<std::unique_ptr<Spectrometer>> open_wasatch_spectrometer(UsbOpener opener) {
  auto probe = opener();
  if (!probe) return tl::unexpected(to_error(probe.error(), "open wasatch spectrometer"));
  const auto& d = (*probe)->description();
  const WasatchModel* model = d.vendor_id == k_wasatch_vendor_id ? find_wasatch_model(d.product_id) : nullptr;
  if (!model) return fail(Errc::unsupported, "usb device is not a Wasatch model in the table (24aa:1000, 2000, 4000)");
  auto shared_probe = std::make_shared<std::unique_ptr<UsbTransport>>(std::move(*probe));
  UsbOpener first = [shared_probe, opener]() -> UsbResult<std::unique_ptr<UsbTransport>> {
    if (*shared_probe) return std::move(*shared_probe);
    return opener();
  };
  auto dev = std::make_unique<WasatchSpectrometer>(*model, first);
  if (auto r = dev->connect(); !r) return tl::unexpected(r.error());
  return std::unique_ptr<Spectrometer>(std::move(dev));
}

}  // namespace ramanbench::instruments
