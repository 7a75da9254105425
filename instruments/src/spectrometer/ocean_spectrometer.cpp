// The OOI driver: open sequence (drain, initialise, status -> spectrum endpoint, EEPROM),
// integration in the model's units, frame reads capped at wMaxPacketSize multiples with the
// model's endpoint split, bad-frame accounting and recovery, opt-in corrections.
#include <algorithm>
#include <thread>

#include "spectrometer/ocean_spectrometer_impl.hpp"

namespace ramanbench::instruments {

OceanSpectrometer::OceanSpectrometer(const OceanModel& model, UsbOpener opener, OceanOpenOptions options)
    : model_(model), opener_(std::move(opener)), options_(options) {
  identity_.vendor = "Ocean Optics";
  identity_.model = std::string(model.name);
  identity_.vendor_id = k_ocean_vendor_id;
  identity_.product_id = model.product_id;
}

Result<void> OceanSpectrometer::send(std::initializer_list<std::uint8_t> bytes) {
  std::vector<std::uint8_t> v(bytes);
  return send(v);
}

Result<void> OceanSpectrometer::send(std::span<const std::uint8_t> bytes) {
  auto r = usb_->bulk_out(model_.out_ep, bytes, UsbTimeout(1000));
  if (!r) return tl::unexpected(to_error(r.error(), identity_.model + " command " + detail::hex_byte(bytes[0])));
  return {};
}

Result<std::vector<std::uint8_t>> OceanSpectrometer::read_reply(std::size_t expected) {
  // Replies are read with exactly wMaxPacketSize (never a hard-coded size; docs/protocols.md, "USB packet sizes").
  std::vector<std::uint8_t> buf(std::max<std::size_t>(usb_->max_packet_size(model_.reply_ep), expected));
  auto r = usb_->bulk_in(model_.reply_ep, buf, UsbTimeout(1000));
  if (!r) return tl::unexpected(to_error(r.error(), identity_.model + " reply"));
  buf.resize(*r);
  return buf;
}

void OceanSpectrometer::drain() {
  std::vector<std::uint8_t> buf(8192);
  for (std::uint8_t ep : {model_.reply_ep, spectrum_ep_, model_.split_first_ep.value_or(0)}) {
    if (ep == 0) continue;
    for (int i = 0; i < 16; ++i)
      if (!usb_->bulk_in(ep, buf, options_.drain_timeout)) break;
  }
}

Result<void> OceanSpectrometer::connect() {
  auto t = opener_();
  if (!t) return tl::unexpected(to_error(t.error(), "open " + identity_.model));
  usb_ = std::move(*t);
  if (usb_->description().product_id != model_.product_id)
    return fail(Errc::device, "device with product id " + std::to_string(usb_->description().product_id) +
                                  " is not a " + identity_.model);
  spectrum_ep_ = model_.spectrum_ep_high_speed;
  drain();
  if (auto r = send({ocean_op::initialize}); !r) return r;
  if (options_.init_wait.count() > 0) std::this_thread::sleep_for(options_.init_wait);
  if (auto r = send({ocean_op::query_status}); !r) return r;
  auto status = read_reply(16);
  if (!status) return tl::unexpected(status.error());
  if (status->size() < 16)
    return fail(Errc::device,
                identity_.model + " status reply is " + std::to_string(status->size()) + " bytes, not 16");
  if ((*status)[14] == 0x80) {
    spectrum_ep_ = model_.spectrum_ep_high_speed;
  } else if ((*status)[14] == 0x00) {
    spectrum_ep_ = model_.spectrum_ep_full_speed;
  } else {
    return fail(Errc::device, identity_.model + " status byte 14 (link speed) is " + std::to_string((*status)[14]));
  }
  if (auto r = read_eeprom(); !r) return r;
  return apply_settings();
}

Result<std::vector<std::uint8_t>> OceanSpectrometer::eeprom_dump() {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected");
  std::vector<std::uint8_t> out;
  for (int slot = 0; slot < 20; ++slot) {
    if (auto r = send({ocean_op::query_eeprom, static_cast<std::uint8_t>(slot)}); !r) return tl::unexpected(r.error());
    auto reply = read_reply(k_ocean_eeprom_reply_bytes);
    if (!reply) return tl::unexpected(reply.error());
    if (reply->size() != k_ocean_eeprom_reply_bytes)
      return fail(Errc::device, "eeprom slot " + std::to_string(slot) + ": reply of " + std::to_string(reply->size()) +
                                    " bytes, not 17");
    out.insert(out.end(), reply->begin(), reply->end());
  }
  return out;
}

Result<std::string> OceanSpectrometer::slot_text(int slot) {
  if (auto r = send({ocean_op::query_eeprom, static_cast<std::uint8_t>(slot)}); !r) return tl::unexpected(r.error());
  auto reply = read_reply(k_ocean_eeprom_reply_bytes);
  if (!reply) return tl::unexpected(reply.error());
  if (slot == k_ocean_saturation_slot) {
    // Binary, not ASCII: a little-endian u16 at slot bytes 4-5, i.e. reply bytes 6-7 after
    // the echoed request (pyseabreeze: struct.unpack("<H", ret[6:8]); libseabreeze:
    // SaturationEEPROMSlotFeature reads (*slot)[4] | (*slot)[5] << 8 of the stripped slot).
    if (reply->size() < 8 || (*reply)[0] != ocean_op::query_eeprom || (*reply)[1] != slot)
      return fail(Errc::device, "eeprom slot 17: bad saturation reply");
    return std::to_string((*reply)[6] | ((*reply)[7] << 8));
  }
  return decode_ocean_slot(*reply, slot);
}

Result<void> OceanSpectrometer::read_eeprom() {
  auto serial = slot_text(0);
  if (!serial) return tl::unexpected(serial.error());
  identity_.serial = *serial;
  identity_.firmware = "OOI";
  std::vector<double> wl;
  for (int slot = 1; slot <= 4; ++slot) {
    auto text = slot_text(slot);
    if (!text) return tl::unexpected(text.error());
    auto v = parse_ocean_slot_number(*text, slot);
    if (!v) {
      log_.warn(identity_.model, "eeprom", v.error().message);
      return tl::unexpected(v.error());
    }
    wl.push_back(*v);
  }
  wavelength_coeffs_ = wl;
  std::vector<double> nl;
  for (int slot = 6; slot <= 13; ++slot) {
    auto text = slot_text(slot);
    if (!text) return tl::unexpected(text.error());
    auto v = parse_ocean_slot_number(*text, slot);
    nl.push_back(v ? *v : 0.0);
    if (!v) log_.warn(identity_.model, "eeprom-nl", v.error().message + "; nonlinearity unavailable");
  }
  auto order_text = slot_text(14);
  if (!order_text) return tl::unexpected(order_text.error());
  auto order = parse_ocean_slot_number(*order_text, 14);
  nonlinearity_.clear();
  if (order && *order >= 1 && *order <= 7)
    nonlinearity_.assign(nl.begin(), nl.begin() + static_cast<std::ptrdiff_t>(*order) + 1);
  auto sat = slot_text(k_ocean_saturation_slot);
  if (!sat) return tl::unexpected(sat.error());
  const double s = std::stod(*sat);
  saturation_ = s > 0 ? s : static_cast<double>(model_.max_count);
  return {};
}

Result<void> OceanSpectrometer::apply_settings() {
  const auto sent = static_cast<std::uint32_t>(integration_.count() / model_.integration_unit_us);
  std::array<std::uint8_t, 5> cmd{
      ocean_op::set_integration, static_cast<std::uint8_t>(sent & 0xFF), static_cast<std::uint8_t>((sent >> 8) & 0xFF),
      static_cast<std::uint8_t>((sent >> 16) & 0xFF), static_cast<std::uint8_t>(sent >> 24)};
  if (auto r = send(cmd); !r) return r;
  const auto trig = model_.trigger_normal;
  if (auto r = send(
          {ocean_op::set_trigger_mode, static_cast<std::uint8_t>(trig & 0xFF), static_cast<std::uint8_t>(trig >> 8)});
      !r)
    return r;
  ++generation_;
  return {};
}

Result<void> OceanSpectrometer::set_integration(Microseconds t) {
  if (t < model_.min_integration || t >= model_.max_integration)
    return fail(Errc::invalid_argument, identity_.model + ": integration " + std::to_string(t.count()) +
                                            " us outside [" + std::to_string(model_.min_integration.count()) + ", " +
                                            std::to_string(model_.max_integration.count()) + ") us");
  if (t.count() % model_.integration_unit_us != 0)
    return fail(Errc::invalid_argument, identity_.model + ": integration must be a multiple of " +
                                            std::to_string(model_.integration_unit_us) + " us");
  integration_ = t;
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected");
  return apply_settings();
}

Result<void> OceanSpectrometer::set_averaging(int scans) { return detail::set_averaging(scans, averaging_); }

Result<std::vector<std::uint16_t>> OceanSpectrometer::read_frame() {
  if (auto r = send({ocean_op::request_spectrum}); !r) return tl::unexpected(r.error());
  const auto timeout = std::chrono::duration_cast<UsbTimeout>(integration_) + options_.timeout_margin;
  std::vector<std::uint8_t> frame;
  frame.reserve(model_.frame_bytes());
  auto read_part = [&](std::uint8_t ep, std::size_t bytes) {
    return detail::append_bulk_in(*usb_, ep, bytes, timeout, frame, identity_.model + " spectrum");
  };
  if (model_.split_first_ep && spectrum_ep_ == model_.spectrum_ep_high_speed) {
    if (auto r = read_part(*model_.split_first_ep, model_.split_first_bytes); !r) return tl::unexpected(r.error());
    if (frame.size() == model_.split_first_bytes)
      if (auto r = read_part(spectrum_ep_, model_.frame_bytes() - model_.split_first_bytes); !r)
        return tl::unexpected(r.error());
  } else {
    if (auto r = read_part(spectrum_ep_, model_.frame_bytes()); !r) return tl::unexpected(r.error());
  }
  return decode_ocean_frame(frame, model_.pixels);
}

Result<std::vector<std::uint16_t>> OceanSpectrometer::good_frame() {
  int bad_in_a_row = 0;
  bool recovered = false;
  for (;;) {
    auto f = read_frame();
    if (f) return f;
    if (f.error().code != Errc::device) return f;  // timeouts and unplugs are the caller's
    ++bad_frames_;
    ++bad_in_a_row;
    log_.warn(identity_.model, "frame", f.error().message);
    drain();
    if (bad_in_a_row >= 3) {
      if (recovered)
        return fail(Errc::device, identity_.model + ": 3 consecutive bad frames after recovery: " + f.error().message);
      // docs/protocols.md, "Ocean frames and corrections": three bad frames in a row -> reopen,
      // re-initialise, re-apply settings.
      if (auto r = reconnect(); !r) return tl::unexpected(r.error());
      recovered = true;
      bad_in_a_row = 0;
    }
  }
}

Result<SpectrumFrame> OceanSpectrometer::acquire(const AcquireOptions& options, std::stop_token stop) {
  if (!usb_) return fail(Errc::not_found, identity_.model + ": not connected (reconnect first)");
  // After any settings change, one exposure is thrown away: it may have started under the old
  // settings (docs/protocols.md, "Throwaway frames after a settings change").
  if (exposed_generation_ != generation_) {
    if (stop.stop_requested()) return fail(Errc::cancelled, "acquisition cancelled");
    auto f = good_frame();
    if (!f) return tl::unexpected(f.error());
    exposed_generation_ = generation_;
  }
  SpectrumFrame out;
  out.integration = integration_;
  out.settings_generation = generation_;
  out.counts.assign(model_.pixels, 0.0);
  for (int k = 0; k < averaging_; ++k) {
    if (stop.stop_requested()) return fail(Errc::cancelled, "acquisition cancelled");
    auto f = good_frame();
    if (!f) return tl::unexpected(f.error());
    for (std::size_t i = 0; i < f->size(); ++i) out.counts[i] += (*f)[i];
    out.raw = std::move(*f);
  }
  for (auto& c : out.counts) c /= averaging_;
  out.averaged = averaging_;
  out.saturated_pixels = static_cast<std::size_t>(
      std::count_if(out.raw.begin(), out.raw.end(), [&](std::uint16_t v) { return v >= saturation_; }));
  if (averaging_ > 1) out.processing.push_back("average(" + std::to_string(averaging_) + ")");
  auto c = correct_ocean_counts(out.counts, model_.electric_dark, nonlinearity_, options.electric_dark,
                                options.nonlinearity);
  if (c.dark_applied)
    out.processing.push_back("electric_dark(pixels " + std::to_string(model_.electric_dark.first) + "-" +
                             std::to_string(model_.electric_dark.second) + ")");
  if (c.nonlinearity_applied)
    out.processing.push_back("nonlinearity(order " + std::to_string(nonlinearity_.size() - 1) + ")");
  if (!c.warning.empty()) log_.warn(identity_.model, "nonlinearity", c.warning);
  out.timestamp_utc = spectra::utc_now_iso8601();
  return out;
}

Result<void> OceanSpectrometer::reconnect() {
  usb_.reset();
  if (auto r = connect(); !r) {
    usb_.reset();
    return r;
  }
  return {};
}

Result<std::unique_ptr<Spectrometer>> open_ocean_spectrometer(UsbOpener opener, const OceanOpenOptions& options) {
  auto probe = opener();
  if (!probe) return tl::unexpected(to_error(probe.error(), "open ocean spectrometer"));
  const auto pid = (*probe)->description().product_id;
  const OceanModel* model = find_ocean_model(pid);
  if (!model || (*probe)->description().vendor_id != k_ocean_vendor_id)
    return fail(Errc::unsupported, "usb device is not an Ocean model in the table (USB2000+, USB4000)");
  auto shared_probe = std::make_shared<std::unique_ptr<UsbTransport>>(std::move(*probe));
  // The first connect reuses the probe's handle; reconnects open afresh.
  UsbOpener first = [shared_probe, opener]() -> UsbResult<std::unique_ptr<UsbTransport>> {
    if (*shared_probe) return std::move(*shared_probe);
    return opener();
  };
  auto dev = std::make_unique<OceanSpectrometer>(*model, first, options);
  if (auto r = dev->connect(); !r) return tl::unexpected(r.error());
  return std::unique_ptr<Spectrometer>(std::move(dev));
}

}  // namespace ramanbench::instruments
