// The Ocean Optics legacy-protocol (OOI) model table: IDs, endpoints, frame layout,
// integration units and limits, electric-dark pixels (docs/protocols.md, "Ocean legacy USB protocol"), for the
// driver and discovery. The simulator keeps its own table (sim_ocean_unit.hpp) and includes nothing of this.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::instruments {

inline constexpr std::uint16_t k_ocean_vendor_id = 0x2457;

namespace ocean_op {
inline constexpr std::uint8_t initialize = 0x01;
inline constexpr std::uint8_t set_integration = 0x02;
inline constexpr std::uint8_t query_eeprom = 0x05;
inline constexpr std::uint8_t request_spectrum = 0x09;
inline constexpr std::uint8_t set_trigger_mode = 0x0A;
inline constexpr std::uint8_t query_status = 0xFE;
}  // namespace ocean_op

inline constexpr std::uint8_t k_ocean_sync_byte = 0x69;
inline constexpr std::size_t k_ocean_eeprom_reply_bytes = 17;
inline constexpr std::uint8_t k_ocean_saturation_slot = 0x11;

struct OceanModel {
  std::string_view name;
  std::uint16_t product_id = 0;
  std::size_t pixels = 0;
  std::uint8_t out_ep = 0x01;
  std::uint8_t reply_ep = 0x81;
  std::uint8_t spectrum_ep_high_speed = 0x82;
  std::uint8_t spectrum_ep_full_speed = 0x81;
  std::optional<std::uint8_t> split_first_ep;  // USB4000: the first bytes come from 0x86
  std::size_t split_first_bytes = 0;
  std::uint32_t integration_unit_us = 1;  // the sent value is us / unit
  Microseconds min_integration{0};
  Microseconds max_integration{0};
  std::uint16_t max_count = 65535;
  std::pair<std::size_t, std::size_t> electric_dark;  // 0-based, inclusive
  std::uint16_t trigger_normal = 0;                   // model-specific trigger numbering

  [[nodiscard]] std::size_t frame_bytes() const { return pixels * 2 + 1; }
};

std::span<const OceanModel> ocean_models();
const OceanModel* find_ocean_model(std::uint16_t product_id);

}  // namespace ramanbench::instruments
