// The Mini-Circuits PWR-SEN HID protocol (docs/protocols.md, "PWR-SEN power meter") as pure functions: requests
// as the exact bytes handed to hid_write (the 0x00 report-ID prefix, then one 64-byte report)
// and strict decoders for the 64-byte replies. No I/O here. The driver's own: the simulated
// sensor keeps its own table (sim_power_sensor.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ramanbench/instruments/power_meter.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments::pwrsen {

inline constexpr std::uint16_t k_vendor_id = 0x20CE;
inline constexpr std::uint16_t k_product_id = 0x0011;
inline constexpr std::size_t k_report_size = 64;
inline constexpr std::size_t k_write_size = k_report_size + 1;  // report ID 0x00 + report

inline constexpr std::uint8_t k_cmd_mode = 15;          // [15, 0] low noise, [15, 1] fast
inline constexpr std::uint8_t k_cmd_read_power = 102;   // [102, word MSB, word LSB]
inline constexpr std::uint8_t k_cmd_temperature = 103;  // ASCII degC ending in 0
inline constexpr std::uint8_t k_cmd_model = 104;        // ASCII name ending in 0
inline constexpr std::uint8_t k_cmd_serial = 105;       // ASCII serial ending in 0

using WriteBuffer = std::array<std::uint8_t, k_write_size>;
using Report = std::array<std::uint8_t, k_report_size>;

WriteBuffer encode_read_power(std::uint16_t calibration_word);
WriteBuffer encode_mode(PowerMeterMode mode);
WriteBuffer encode_model_request();
WriteBuffer encode_serial_request();
WriteBuffer encode_temperature_request();

// Checks a reply's length (exactly 64 bytes) and its echo byte.
Result<void> check_reply(std::span<const std::uint8_t> reply, std::uint8_t command);
// Power reply: echo 102, bytes 1-6 the dBm value in ASCII, then padding up to byte 7: 0x00
// (the notes), 0xFF or spaces (some firmware).
Result<double> decode_power_dbm(std::span<const std::uint8_t> reply);
// Mode reply: echo 15.
Result<void> decode_mode_ack(std::span<const std::uint8_t> reply);
// Model / serial / temperature: echo, then printable ASCII ending in 0, 0xFF or the report's
// end (trailing spaces dropped).
Result<std::string> decode_text(std::span<const std::uint8_t> reply, std::uint8_t command);
Result<double> decode_temperature_c(std::span<const std::uint8_t> reply);

// [-+]?digits[.digits] and nothing else (no spaces, exponents, inf or nan).
Result<double> parse_strict_decimal(std::string_view text);
// P(mW) = 10^(dBm/10).
double dbm_to_mw(double dbm);
double mw_to_dbm(double mw);
// The device's way of writing a reading: at most 6 characters, two decimals where they fit
// ("-12.25", "19.03", "-60.00", "-100.0").
std::string format_dbm(double dbm);

// The calibration word for a wavelength or frequency under a profile (see power_meter.hpp).
Result<std::uint16_t> calibration_word_for_wavelength(PowerMeterProfile profile, double wavelength_nm);
Result<std::uint16_t> calibration_word_for_frequency(PowerMeterProfile profile, unsigned frequency_mhz);

}  // namespace ramanbench::instruments::pwrsen
