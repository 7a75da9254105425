// A simulated Wasatch Photonics unit, as the simulator knows it: its own table of the
// protocol and of the EEPROM, written from Wasatch.PY and never from the driver's tables
// (docs/protocols.md, "Simulators apart from drivers"):
//   wasatch/EEPROM.py (read_eeprom / EEPROM_FIELDS: 64-byte pages, little-endian fields;
//     page 1 byte 28 max_temp_degC, byte 30 min_temp_degC, both s16),
//   wasatch/FeatureIdentificationDevice.py (opcodes; FX2 units take no data stage except on
//     0xD2, 0xEB and the 40-bit laser-modulation commands, which carry 8 bytes; ARM units carry
//     8 bytes on every OUT; get_line reads 0x82 then 0x86 on 2048-pixel FX2 units; Series-XS:
//     the read-back of 0xE2 is not reliable, frames may take 8 exposures after a change),
//   wasatch/SpectrometerSettings.py (is_arm, is_xs).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments::sim_wasatch {

inline constexpr std::uint16_t k_vendor = 0x24AA;
inline constexpr std::uint16_t k_pid_fx2_silicon = 0x1000;
inline constexpr std::uint16_t k_pid_fx2_ingaas = 0x2000;
inline constexpr std::uint16_t k_pid_arm = 0x4000;

// FeatureIdentificationDevice.py opcodes (bRequest).
namespace op {
inline constexpr std::uint8_t acquire = 0xAD;
inline constexpr std::uint8_t set_integration_ms = 0xB2;  // wValue bits 0-15, wIndex bits 16-23
inline constexpr std::uint8_t get_integration_ms = 0xBF;
inline constexpr std::uint8_t set_detector_offset = 0xB6;  // s16
inline constexpr std::uint8_t set_detector_gain = 0xB7;    // "FunkyFloat": MSB integer, LSB 1/256ths
inline constexpr std::uint8_t get_detector_gain = 0xC5;
inline constexpr std::uint8_t get_detector_offset = 0xC4;
inline constexpr std::uint8_t get_firmware = 0xC0;
inline constexpr std::uint8_t get_fpga = 0xB4;
inline constexpr std::uint8_t set_laser_enable = 0xBE;
inline constexpr std::uint8_t get_laser_enable = 0xE2;
inline constexpr std::uint8_t set_mod_enable = 0xBD;
inline constexpr std::uint8_t set_mod_period_us = 0xC7;  // 40 bit: wValue, wIndex, data[0]
inline constexpr std::uint8_t set_mod_width_us = 0xDB;
inline constexpr std::uint8_t set_mod_delay_us = 0xC6;
inline constexpr std::uint8_t set_mod_duration = 0xB9;
inline constexpr std::uint8_t set_high_gain = 0xEB;
inline constexpr std::uint8_t set_trigger_source = 0xD2;  // 0 internal, 1 external
inline constexpr std::uint8_t get_trigger_source = 0xD3;
inline constexpr std::uint8_t set_tec_enable = 0xD6;
inline constexpr std::uint8_t get_detector_temp = 0xD7;  // big-endian 12-bit ADC
inline constexpr std::uint8_t set_tec_setpoint = 0xD8;   // 12-bit DAC
inline constexpr std::uint8_t can_laser_fire = 0xEF;
inline constexpr std::uint8_t upper = 0xFF;               // second tier, sub-opcode in wValue
inline constexpr std::uint16_t upper_read_eeprom = 0x01;  // wIndex = page, 64 bytes
inline constexpr std::uint16_t upper_laser_firing = 0x0D;
inline constexpr std::uint16_t upper_get_watchdog = 0x17;
inline constexpr std::uint16_t upper_set_watchdog = 0x18;
}  // namespace op

inline constexpr std::size_t k_page_bytes = 64;

// The EEPROM fields the simulated unit is built from (EEPROM.py names).
struct Fields {
  std::string model;
  std::string serial_number;
  bool has_cooling = false;
  bool has_laser = false;
  std::uint16_t feature_mask = 0;
  std::uint16_t startup_integration_time_ms = 10;
  std::int16_t startup_temp_degC = 15;
  std::uint8_t startup_triggering_scheme = 0;
  float detector_gain = 1.9f;
  std::int16_t detector_offset = 0;
  std::array<float, 5> wavecal{};
  std::array<float, 3> degC_to_dac{};
  std::int16_t max_temp_degC = 20;
  std::int16_t min_temp_degC = 10;
  std::array<float, 3> adc_to_degC{};
  std::string detector = "S10141";
  std::uint16_t active_pixels_horizontal = 1024;
  std::array<float, 4> laser_power{};  // percent = sum c_i mW^i
  float max_laser_power_mW = 0;
  float min_laser_power_mW = 0;
  float excitation_nm = 0;
  std::uint32_t min_integration_time_ms = 1;
  std::uint32_t max_integration_time_ms = 60000;
  std::uint16_t laser_watchdog_sec = 10;
  std::uint8_t format = 18;
};

// A unit: its product ID and the EEPROM pages it answers (8, or 9 for a Series-XS).
struct Unit {
  std::uint16_t product_id = k_pid_fx2_silicon;
  std::vector<std::array<std::uint8_t, k_page_bytes>> pages;

  [[nodiscard]] bool arm() const { return product_id == k_pid_arm; }
  // SpectrometerSettings.is_xs(): an ARM unit whose detector is an IMX or whose model names
  // a Series-XS ("XS", "SIG", "MICRO").
  [[nodiscard]] bool xs() const;
  [[nodiscard]] Fields fields() const;  // decoded from the pages
};

// The pages for a set of fields (EEPROM.py write layout).
std::vector<std::array<std::uint8_t, k_page_bytes>> encode_pages(const Fields& f);
// The 785 nm unit the simulator plays by default (ENLIGHTEN's test unit WP-00887, cooled, TEC
// 10..20 degC, a 450 mW laser with interlock feedback).
Fields wasatch_785_fields();
Unit make_unit(const Fields& f, std::uint16_t product_id = k_pid_fx2_silicon);
// A dump: pages 0..7 (512 bytes) or 0..8 (576 bytes), page 0 first, as read with 0xFF/0x01.
std::vector<std::uint8_t> dump(const Unit& unit);
Result<Unit> unit_from_dump(std::span<const std::uint8_t> bytes, std::uint16_t product_id, std::string_view source);

// The detector gain as the unit receives it (FunkyFloat) and back.
std::uint16_t gain_to_wire(float gain);
float gain_from_wire(std::uint16_t wire);

}  // namespace ramanbench::instruments::sim_wasatch
