// Wasatch Photonics USB protocol constants and EEPROM layout of the driver (docs/protocols.md),
// after Wasatch.PY's FeatureIdentificationDevice.py and EEPROM.py. The simulator keeps its own
// table (sim_wasatch_unit.hpp) and includes nothing of this.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

inline constexpr std::uint16_t k_wasatch_vendor_id = 0x24AA;

namespace wasatch_op {
inline constexpr std::uint8_t acquire = 0xAD;
inline constexpr std::uint8_t set_integration = 0xB2;
inline constexpr std::uint8_t get_integration = 0xBF;
inline constexpr std::uint8_t laser_enable = 0xBE;
inline constexpr std::uint8_t get_laser_enabled = 0xE2;
inline constexpr std::uint8_t modulation_enable = 0xBD;
inline constexpr std::uint8_t modulation_period = 0xC7;
inline constexpr std::uint8_t modulation_width = 0xDB;
inline constexpr std::uint8_t detector_gain = 0xB7;    // FunkyFloat: MSB integer part, LSB 256ths
inline constexpr std::uint8_t detector_offset = 0xB6;  // s16
inline constexpr std::uint8_t trigger_source = 0xD2;   // FX2 only, 8-byte data stage; 0 = internal
inline constexpr std::uint8_t can_laser_fire = 0xEF;
inline constexpr std::uint8_t tec_enable = 0xD6;
inline constexpr std::uint8_t tec_setpoint = 0xD8;
inline constexpr std::uint8_t detector_temperature = 0xD7;
inline constexpr std::uint8_t firmware_revision = 0xC0;
inline constexpr std::uint8_t fpga_revision = 0xB4;
inline constexpr std::uint8_t second_tier = 0xFF;
// second-tier sub-opcodes (wValue)
inline constexpr std::uint16_t read_eeprom = 0x01;
inline constexpr std::uint16_t laser_is_firing = 0x0D;
inline constexpr std::uint16_t get_watchdog = 0x17;
inline constexpr std::uint16_t set_watchdog = 0x18;
}  // namespace wasatch_op

inline constexpr std::uint8_t k_wasatch_out = 0x40;  // vendor, host -> device
inline constexpr std::uint8_t k_wasatch_in = 0xC0;   // vendor, device -> host
inline constexpr std::size_t k_wasatch_page_bytes = 64;
inline constexpr std::size_t k_wasatch_pages = 8;

struct WasatchModel {
  std::string_view name;
  std::uint16_t product_id = 0;
  bool arm = false;  // ARM units carry an 8-byte zero payload on OUT transfers
};
std::span<const WasatchModel> wasatch_models();
const WasatchModel* find_wasatch_model(std::uint16_t product_id);

// The EEPROM fields RamanBench uses, decoded from the eight pages.
struct WasatchEeprom {
  std::string model;
  std::string serial;
  std::string detector;  // page 2 bytes 0-15
  bool has_cooling = false;
  bool has_laser = false;
  std::uint16_t feature_mask = 0;
  std::array<double, 5> wavelength_coeffs{};  // c0..c4
  std::uint16_t active_pixels = 0;
  double excitation_nm = 0;
  std::array<double, 4> laser_power_coeffs{};  // percent = sum c_i mW^i
  double max_laser_mw = 0;
  double min_laser_mw = 0;
  std::uint32_t min_integration_ms = 1;
  std::uint32_t max_integration_ms = 60000;
  std::uint16_t watchdog_s = 10;
  std::array<double, 3> degc_to_dac{};
  std::array<double, 3> adc_to_degc{};
  std::int16_t tec_min_c = 0;                // page 1 byte 30 (min_temp_degC)
  std::int16_t tec_max_c = 0;                // page 1 byte 28 (max_temp_degC)
  std::uint16_t startup_integration_ms = 0;  // page 0 bytes 43-44 (format >= 3)
  std::int16_t startup_temp_c = 0;           // page 0 bytes 45-46
  float detector_gain = 0;                   // page 0 bytes 48-51 (format >= 3)
  std::int16_t detector_offset = 0;          // page 0 bytes 52-53
  std::uint8_t format = 18;

  [[nodiscard]] bool has_interlock_feedback() const { return (feature_mask & 0x40) != 0; }
  // Gain and offset are pushed at connect from EEPROM format 4 on, as Wasatch.PY does.
  [[nodiscard]] bool has_detector_settings() const { return format >= 4; }
};

// Series-XS (SpectrometerSettings.is_xs): an ARM unit with an IMX detector, or whose model
// names XS, SiG or Micro. Its laser read-back (0xE2) is not reliable and its frames may take
// 8 exposures after a change.
bool is_series_xs(const WasatchModel& model, const WasatchEeprom& e);

// The detector gain as the unit takes it: FunkyFloat, int(round(gain, 5)) in the MSB and
// int((gain - msb) * 256) in the LSB.
std::uint16_t wasatch_gain_word(float gain);
// The bulk read timeout for a frame (FeatureIdentificationDevice.get_line): 2 x T + 1000 ms,
// or 8 x T + 520 ms on a Series-XS.
std::chrono::milliseconds wasatch_frame_timeout(std::chrono::milliseconds integration, bool series_xs);

using WasatchPages = std::array<std::array<std::uint8_t, k_wasatch_page_bytes>, k_wasatch_pages>;

Result<WasatchEeprom> decode_wasatch_eeprom(const WasatchPages& pages);

}  // namespace ramanbench::instruments
