// A simulated Ocean Optics legacy-protocol (OOI) unit, as the simulator knows it. This is the
// simulator's own table of the protocol, written from the reference implementations and never
// from the driver's tables (docs/protocols.md, "Simulators apart from drivers"):
//   python-seabreeze, src/seabreeze/pyseabreeze/devices.py (USB2000PLUS, USB4000: IDs,
//     endpoints, pixel counts, integration limits), protocol.py (OOIProtocol.msgs opcodes),
//     features/eeprom.py (_func_eeprom_read_raw: 17-byte replies, the request echoed),
//     features/spectrometer.py (slot 17 saturation: struct.unpack("<H", ret[6:8]); status
//     0xFE byte 14: 0x80 high speed, 0x00 full speed; USB4000's first 2048 bytes on 0x86);
//   libseabreeze, OOIUSB4KSpectrumTransferHelper.cpp, SaturationEEPROMSlotFeature.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments::sim_ocean {

inline constexpr std::uint16_t k_vendor = 0x2457;
// OOIProtocol.msgs: every command is a bulk OUT on 0x01 whose first byte is the opcode.
inline constexpr std::uint8_t k_init = 0x01;              // "<B"
inline constexpr std::uint8_t k_integration = 0x02;       // "<BI": microseconds, little-endian u32
inline constexpr std::uint8_t k_get_info = 0x05;          // "<BB": EEPROM slot
inline constexpr std::uint8_t k_request_spectrum = 0x09;  // "<B"
inline constexpr std::uint8_t k_trigger_mode = 0x0A;      // "<BH"
inline constexpr std::uint8_t k_status = 0xFE;            // "<B": 16-byte reply
inline constexpr std::uint8_t k_ep_out = 0x01;
inline constexpr std::uint8_t k_ep_low_speed_in = 0x81;  // replies; spectra on a full-speed link
inline constexpr std::uint8_t k_ep_high_speed_in = 0x82;
inline constexpr std::uint8_t k_ep_high_speed_alt = 0x86;
inline constexpr std::uint8_t k_sync = 0x69;  // the last byte of every spectrum

inline constexpr std::size_t k_slots = 20;                            // the dump holds slots 0..19
inline constexpr std::size_t k_slot_data = 15;                        // MAX_EEPROM_SLOT_DATA_LENGTH
inline constexpr std::size_t k_reply_bytes = 17;                      // the 2-byte request echoed, then the slot
inline constexpr std::size_t k_dump_bytes = k_slots * k_reply_bytes;  // 340
inline constexpr int k_saturation_slot = 17;                          // binary u16 LE at slot bytes 4..5

// What differs between the two models (pyseabreeze devices.py).
struct Variant {
  std::string_view uri_name;  // "usb2000plus", "usb4000"
  std::string_view product;   // USB product string
  std::uint16_t product_id = 0;
  std::size_t pixels = 0;           // transferred per spectrum (the sync byte follows)
  std::size_t alt_first_bytes = 0;  // high speed: this many first bytes come on 0x86 (USB4000)
  std::uint32_t min_integration_us = 0;
  std::uint32_t max_integration_us = 0;
  std::pair<std::size_t, std::size_t> optical_black;  // masked pixels, inclusive
};
const Variant& usb2000plus();
const Variant& usb4000();
const Variant* find_variant(std::string_view uri_name);

using Slot = std::array<std::uint8_t, k_slot_data>;

// One unit: its model and what its EEPROM holds.
struct Unit {
  const Variant* variant = nullptr;
  std::array<Slot, k_slots> slots{};
  bool full_speed = false;  // a USB 1.1 link: status byte 14 = 0x00, spectra on 0x81

  [[nodiscard]] std::string text(int slot) const;  // ASCII up to the first NUL
  void set_text(int slot, std::string_view text);
  [[nodiscard]] std::uint16_t saturation() const;
  void set_saturation(std::uint16_t counts);
  // Wavelength coefficients c0..c3 from slots 1..4 (unparseable text reads as 0).
  [[nodiscard]] std::array<double, 4> wavelength_coeffs() const;
};

// A Raman configuration of each model (USB2000+ 780-1025 nm for 785 nm lasers, USB4000
// 528-678 nm for 532 nm), or a linear span LO..HI nm for a unit set up for another
// excitation; the serial is the caller's.
Unit make_unit(const Variant& variant, std::string serial, std::optional<std::pair<double, double>> range_nm = {});

// The reply to query-information 0x05 for a slot: 05, slot, the 15 slot bytes.
std::array<std::uint8_t, k_reply_bytes> slot_reply(const Unit& unit, int slot);
// The dump format: the raw 17-byte replies for slots 0..19, in slot order (340 bytes).
std::vector<std::uint8_t> dump(const Unit& unit);
// A unit from a dump (echo bytes checked); `source` names the file in errors.
Result<Unit> unit_from_dump(const Variant& variant, std::span<const std::uint8_t> bytes, std::string_view source);

}  // namespace ramanbench::instruments::sim_ocean
