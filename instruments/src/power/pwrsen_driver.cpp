// The PWR-SEN power-meter driver over a HidTransport: every request drains stale reports,
// writes one report, and waits (bounded) for the reply whose echo it checks; reads are paced
// at the poll interval on the driver's clock. One owner per device handle: not thread-safe.
#include <cstdio>

#include "power/power_meter_codec.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::instruments {
namespace {

class PwrSenMeter final : public PowerMeter {
 public:
  PwrSenMeter(HidOpener opener, PwrSenOptions options) : opener_(std::move(opener)), options_(std::move(options)) {
    if (!options_.clock) options_.clock = std::shared_ptr<Clock>(&SteadyClock::instance(), [](Clock*) {});
    identity_.uri = options_.uri;
    identity_.vendor_id = pwrsen::k_vendor_id;
    identity_.product_id = pwrsen::k_product_id;
    word_ = options_.profile == PowerMeterProfile::optical ? 785 : 3000;
  }

  Result<void> open() {
    auto t = opener_();
    if (!t) return tl::unexpected(to_error(t.error(), where()));
    transport_ = std::move(*t);
    const auto& d = transport_->description();
    drain();
    auto model = text_query(pwrsen::encode_model_request(), pwrsen::k_cmd_model);
    if (!model) return tl::unexpected(model.error());
    auto serial = text_query(pwrsen::encode_serial_request(), pwrsen::k_cmd_serial);
    if (!serial) return tl::unexpected(serial.error());
    identity_.vendor = d.manufacturer.empty() ? "Mini-Circuits" : d.manufacturer;
    identity_.model = *model;
    identity_.serial = *serial;
    char fw[24];
    std::snprintf(fw, sizeof fw, "bcdDevice %x.%02x", d.release_number >> 8, d.release_number & 0xFF);
    identity_.firmware = fw;
    identity_.vendor_id = d.vendor_id;
    identity_.product_id = d.product_id;
    return apply_mode();
  }

  [[nodiscard]] const PowerMeterIdentity& identity() const override { return identity_; }
  [[nodiscard]] PowerMeterProfile profile() const override { return options_.profile; }

  Result<void> set_wavelength_nm(double wavelength_nm) override {
    auto w = pwrsen::calibration_word_for_wavelength(options_.profile, wavelength_nm);
    if (!w) return fail(w.error().code, where() + ": " + w.error().message);
    word_ = *w;
    return {};
  }
  Result<void> set_frequency_mhz(unsigned frequency_mhz) override {
    auto w = pwrsen::calibration_word_for_frequency(options_.profile, frequency_mhz);
    if (!w) return fail(w.error().code, where() + ": " + w.error().message);
    word_ = *w;
    return {};
  }
  [[nodiscard]] std::uint16_t calibration_word() const override { return word_; }

  Result<void> set_mode(PowerMeterMode mode) override {
    mode_ = mode;
    return apply_mode();
  }
  [[nodiscard]] PowerMeterMode mode() const override { return mode_; }

  void set_poll_interval(Clock::Duration interval) override { options_.poll_interval = interval; }
  [[nodiscard]] Clock::Duration poll_interval() const override { return options_.poll_interval; }

  Result<PowerReading> read_power() override {
    if (!transport_)
      if (auto r = reconnect(); !r) return tl::unexpected(r.error());
    auto& clock = *options_.clock;
    if (last_read_) clock.sleep_until(*last_read_ + options_.poll_interval);
    last_read_ = clock.now();
    auto reply = exchange(pwrsen::encode_read_power(word_), pwrsen::k_cmd_read_power);
    if (!reply) return tl::unexpected(reply.error());
    auto dbm = pwrsen::decode_power_dbm(*reply);
    if (!dbm) return bad(dbm.error());
    PowerReading r;
    r.power_dbm = *dbm;
    r.power_mw = pwrsen::dbm_to_mw(*dbm);
    r.at = clock.now();
    r.timestamp_utc = spectra::utc_now_iso8601();
    return r;
  }

  Result<double> temperature_c() override {
    if (!transport_)
      if (auto r = reconnect(); !r) return tl::unexpected(r.error());
    auto reply = exchange(pwrsen::encode_temperature_request(), pwrsen::k_cmd_temperature);
    if (!reply) return tl::unexpected(reply.error());
    auto t = pwrsen::decode_temperature_c(*reply);
    if (!t) return bad(t.error());
    return *t;
  }

  Result<void> reconnect() override {
    transport_.reset();
    last_read_.reset();
    return open();
  }

  [[nodiscard]] std::uint64_t bad_replies() const override { return bad_replies_; }

 private:
  [[nodiscard]] std::string where() const { return "power meter " + options_.uri; }

  tl::unexpected<Error> bad(const Error& e) {
    ++bad_replies_;
    return tl::unexpected(Error{e.code, where() + ": " + e.message});
  }

  // Reports left over from an earlier request that timed out would otherwise be taken as
  // this request's reply; a zero-timeout read only looks.
  void drain() {
    std::uint8_t buf[pwrsen::k_report_size];
    for (int i = 0; i < options_.drain_limit; ++i)
      if (!transport_->read(buf, HidTimeout(0))) break;
  }

  Result<std::vector<std::uint8_t>> exchange(const pwrsen::WriteBuffer& request, std::uint8_t command) {
    drain();
    auto w = transport_->write(request);
    if (!w) return lost(w.error(), command);
    if (*w != request.size())
      return fail(Errc::device, where() + ": wrote " + std::to_string(*w) + " of " + std::to_string(request.size()) +
                                    " bytes of command " + std::to_string(command));
    std::vector<std::uint8_t> reply(pwrsen::k_report_size);
    auto n = transport_->read(reply, options_.reply_timeout);
    if (!n) {
      if (n.error().code == HidErrc::timeout)
        return fail(Errc::timeout, where() + ": no reply to command " + std::to_string(command) + " within " +
                                       std::to_string(options_.reply_timeout.count()) + " ms");
      return lost(n.error(), command);
    }
    reply.resize(*n);
    if (auto c = pwrsen::check_reply(reply, command); !c) return bad(c.error());
    return reply;
  }

  tl::unexpected<Error> lost(const HidError& e, std::uint8_t command) {
    if (e.code == HidErrc::no_device || e.code == HidErrc::not_found) transport_.reset();
    return tl::unexpected(to_error(e, where() + " (command " + std::to_string(command) + ")"));
  }

  Result<std::string> text_query(const pwrsen::WriteBuffer& request, std::uint8_t command) {
    auto reply = exchange(request, command);
    if (!reply) return tl::unexpected(reply.error());
    auto t = pwrsen::decode_text(*reply, command);
    if (!t) return bad(t.error());
    return *t;
  }

  Result<void> apply_mode() {
    if (!transport_)
      if (auto r = reconnect(); !r) return tl::unexpected(r.error());
    auto reply = exchange(pwrsen::encode_mode(mode_), pwrsen::k_cmd_mode);
    if (!reply) return tl::unexpected(reply.error());
    return {};
  }

  HidOpener opener_;
  PwrSenOptions options_;
  std::unique_ptr<HidTransport> transport_;
  PowerMeterIdentity identity_;
  std::uint16_t word_ = 785;
  PowerMeterMode mode_ = PowerMeterMode::low_noise;
  std::optional<Clock::TimePoint> last_read_;
  std::uint64_t bad_replies_ = 0;
};

}  // namespace

Result<std::unique_ptr<PowerMeter>> open_pwrsen_power_meter(HidOpener opener, PwrSenOptions options) {
  auto m = std::make_unique<PwrSenMeter>(std::move(opener), std::move(options));
  if (auto r = m->open(); !r) return tl::unexpected(r.error());
  return std::unique_ptr<PowerMeter>(std::move(m));
}

}  // namespace ramanbench::instruments
