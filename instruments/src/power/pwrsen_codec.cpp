// PWR-SEN request encoding and strict reply decoding (docs/protocols.md, "PWR-SEN power meter"). Every decoder
// names the byte it rejects, so a garbage answer is one readable line in the log.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "power/power_meter_codec.hpp"

namespace ramanbench::instruments {

std::string_view to_string(PowerMeterMode mode) { return mode == PowerMeterMode::fast ? "fast" : "low-noise"; }
std::string_view to_string(PowerMeterProfile profile) { return profile == PowerMeterProfile::rf ? "rf" : "optical"; }

namespace pwrsen {
namespace {

WriteBuffer request(std::uint8_t command) {
  WriteBuffer b{};  // b[0] = 0x00: hidapi's report ID for a device without numbered reports
  b[1] = command;
  return b;
}

std::string byte_text(std::uint8_t v) {
  char buf[24];
  if (v >= 0x20 && v < 0x7F) {
    std::snprintf(buf, sizeof buf, "0x%02x ('%c')", v, static_cast<char>(v));
  } else {
    std::snprintf(buf, sizeof buf, "0x%02x", v);
  }
  return buf;
}

}  // namespace

WriteBuffer encode_read_power(std::uint16_t calibration_word) {
  auto b = request(k_cmd_read_power);
  b[2] = static_cast<std::uint8_t>(calibration_word >> 8);
  b[3] = static_cast<std::uint8_t>(calibration_word & 0xFF);
  return b;
}

WriteBuffer encode_mode(PowerMeterMode mode) {
  auto b = request(k_cmd_mode);
  b[2] = mode == PowerMeterMode::fast ? 1 : 0;
  return b;
}

WriteBuffer encode_model_request() { return request(k_cmd_model); }
WriteBuffer encode_serial_request() { return request(k_cmd_serial); }
WriteBuffer encode_temperature_request() { return request(k_cmd_temperature); }

Result<void> check_reply(std::span<const std::uint8_t> reply, std::uint8_t command) {
  if (reply.size() != k_report_size)
    return fail(Errc::device, std::string(reply.size() < k_report_size ? "short" : "oversized") + " reply to command " +
                                  std::to_string(command) + ": " + std::to_string(reply.size()) + " bytes, expected " +
                                  std::to_string(k_report_size));
  if (reply[0] != command)
    return fail(Errc::device, "reply byte 0 is " + byte_text(reply[0]) + ", expected the echo " +
                                  std::to_string(command) + " of the command");
  return {};
}

Result<double> parse_strict_decimal(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  const std::size_t int_start = i;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
  bool ok = i > int_start;
  if (ok && i < text.size() && text[i] == '.') {
    const std::size_t frac_start = ++i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    ok = i > frac_start;
  }
  if (!ok || i != text.size()) {
    const std::size_t at = ok ? i : std::min(i, text.size());
    return fail(Errc::parse_error,
                "'" + std::string(text) + "' is not a decimal number (character " + std::to_string(at) +
                    (at < text.size() ? " is " + byte_text(static_cast<std::uint8_t>(text[at])) : " missing") + ")");
  }
  // from_chars: locale-independent, and it rejects nothing the grammar above let through
  // except a leading '+', which it does not take.
  const auto body = text.front() == '+' ? text.substr(1) : text;
  double v = 0;
  std::from_chars(body.data(), body.data() + body.size(), v);
  return v;
}

namespace {
// What may follow a value or a text in a reply: 0x00 as the programming notes have it, or the
// 0xFF or space padding some firmware sends instead.
bool is_padding(std::uint8_t c) { return c == 0x00 || c == 0xFF || c == ' '; }
}  // namespace

Result<double> decode_power_dbm(std::span<const std::uint8_t> reply) {
  if (auto r = check_reply(reply, k_cmd_read_power); !r) return tl::unexpected(r.error());
  // Bytes 1-6: the value; then padding up to byte 7, which ends it.
  std::size_t i = 1;
  std::string text;
  for (; i <= 6 && !is_padding(reply[i]); ++i) {
    const auto c = reply[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+'))
      return fail(Errc::device,
                  "power reply byte " + std::to_string(i) + " is " + byte_text(c) + ", not part of a dBm value");
    text += static_cast<char>(c);
  }
  for (std::size_t j = i; j <= 7; ++j) {
    if (is_padding(reply[j])) continue;
    if (text.empty())  // the value does not start at byte 1
      return fail(Errc::device, "power reply byte 1 is " + byte_text(reply[1]) + ", not part of a dBm value");
    return fail(Errc::device, "power reply byte " + std::to_string(j) + " is " + byte_text(reply[j]) +
                                  " after the value's end (expected 0x00, 0xff or a space)");
  }
  if (text.empty()) return fail(Errc::device, "power reply bytes 1-6 hold no value");
  auto v = parse_strict_decimal(text);
  if (!v) return fail(Errc::device, "power reply: " + v.error().message);
  return *v;
}

Result<void> decode_mode_ack(std::span<const std::uint8_t> reply) { return check_reply(reply, k_cmd_mode); }

Result<std::string> decode_text(std::span<const std::uint8_t> reply, std::uint8_t command) {
  if (auto r = check_reply(reply, command); !r) return tl::unexpected(r.error());
  // Printable ASCII from byte 1 up to a 0 (the notes) or 0xFF padding, or to the end of the
  // report; trailing space padding is not part of the text.
  std::string text;
  for (std::size_t i = 1; i < reply.size(); ++i) {
    const auto c = reply[i];
    if (c == 0x00 || c == 0xFF) break;
    if (c < 0x20 || c >= 0x7F)
      return fail(Errc::device, "reply to command " + std::to_string(command) + ": byte " + std::to_string(i) + " is " +
                                    byte_text(c) + ", not printable ASCII");
    text += static_cast<char>(c);
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.empty()) return fail(Errc::device, "reply to command " + std::to_string(command) + " is empty");
  return text;
}

Result<double> decode_temperature_c(std::span<const std::uint8_t> reply) {
  auto t = decode_text(reply, k_cmd_temperature);
  if (!t) return tl::unexpected(t.error());
  auto v = parse_strict_decimal(*t);
  if (!v) return fail(Errc::device, "temperature reply: " + v.error().message);
  return *v;
}

double dbm_to_mw(double dbm) { return std::pow(10.0, dbm / 10.0); }
double mw_to_dbm(double mw) { return 10.0 * std::log10(mw); }

std::string format_dbm(double dbm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", dbm);
  if (std::string(buf).size() > 6) std::snprintf(buf, sizeof buf, "%.1f", dbm);
  if (std::string(buf).size() > 6) std::snprintf(buf, sizeof buf, "%.0f", dbm);
  return buf;
}

Result<std::uint16_t> calibration_word_for_wavelength(PowerMeterProfile profile, double wavelength_nm) {
  if (profile == PowerMeterProfile::rf)
    return fail(Errc::unsupported, "profile rf takes a frequency in MHz, not a wavelength (use profile=optical)");
  if (!(wavelength_nm >= 200 && wavelength_nm <= 2000))
    return fail(Errc::invalid_argument, "wavelength_nm " + std::to_string(wavelength_nm) + " is outside 200-2000 nm");
  return static_cast<std::uint16_t>(std::lround(wavelength_nm));
}

Result<std::uint16_t> calibration_word_for_frequency(PowerMeterProfile profile, unsigned frequency_mhz) {
  if (profile == PowerMeterProfile::optical)
    return fail(Errc::unsupported, "profile optical takes a wavelength in nm, not a frequency (use profile=rf)");
  if (frequency_mhz < 1 || frequency_mhz > 6000)
    return fail(Errc::invalid_argument, "frequency_mhz " + std::to_string(frequency_mhz) + " is outside 1-6000 MHz");
  return static_cast<std::uint16_t>(frequency_mhz);
}

}  // namespace pwrsen
}  // namespace ramanbench::instruments
