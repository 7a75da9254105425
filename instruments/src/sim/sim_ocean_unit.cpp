// The simulator's OOI unit table and EEPROM image (sim_ocean_unit.hpp cites the references).
#include "ramanbench/instruments/sim_ocean_unit.hpp"

#include <cstdio>
#include <cstdlib>

namespace ramanbench::instruments::sim_ocean {
namespace {

// pyseabreeze devices.py: USB2000PLUS (2048 px, integration 1000 us .. 655350000 us, dark
// pixels 6..20) and USB4000 (3840 px transferred, 10 us .. 65535000 us, dark pixels 5..15).
const Variant k_usb2000plus{"usb2000plus", "USB2000+", 0x101E, 2048, 0, 1000, 655'350'000, {6, 20}};
const Variant k_usb4000{"usb4000", "USB4000", 0x1022, 3840, 2048, 10, 65'535'000, {5, 15}};

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}

}  // namespace

const Variant& usb2000plus() { return k_usb2000plus; }
const Variant& usb4000() { return k_usb4000; }
const Variant* find_variant(std::string_view uri_name) {
  if (uri_name == k_usb2000plus.uri_name) return &k_usb2000plus;
  if (uri_name == k_usb4000.uri_name) return &k_usb4000;
  return nullptr;
}

std::string Unit::text(int slot) const {
  std::string s;
  for (auto b : slots[static_cast<std::size_t>(slot)]) {
    if (b == 0) break;
    s += static_cast<char>(b);
  }
  return s;
}

void Unit::set_text(int slot, std::string_view text) {
  Slot s{};
  for (std::size_t i = 0; i < text.size() && i < k_slot_data; ++i) s[i] = static_cast<std::uint8_t>(text[i]);
  slots[static_cast<std::size_t>(slot)] = s;
}

std::uint16_t Unit::saturation() const {
  const auto& s = slots[k_saturation_slot];
  return static_cast<std::uint16_t>(s[4] | (s[5] << 8));
}

void Unit::set_saturation(std::uint16_t counts) {
  auto& s = slots[k_saturation_slot];
  s[4] = static_cast<std::uint8_t>(counts & 0xFF);
  s[5] = static_cast<std::uint8_t>(counts >> 8);
}

std::array<double, 4> Unit::wavelength_coeffs() const {
  std::array<double, 4> c{};
  for (int i = 0; i < 4; ++i) {
    const std::string t = text(1 + i);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    c[static_cast<std::size_t>(i)] = end != t.c_str() ? v : 0.0;
  }
  return c;
}

Unit make_unit(const Variant& variant, std::string serial, std::optional<std::pair<double, double>> range_nm) {
  Unit u;
  u.variant = &variant;
  std::array<double, 4> c = variant.pixels == 2048 ? std::array<double, 4>{779.8, 0.1254, -1.1e-6, 0}
                                                   : std::array<double, 4>{528.2, 0.0402, -6.2e-7, 0};
  if (range_nm)
    c = {range_nm->first, (range_nm->second - range_nm->first) / static_cast<double>(variant.pixels - 1), 0, 0};
  u.set_text(0, serial);
  for (int i = 0; i < 4; ++i) u.set_text(1 + i, format_g(c[static_cast<std::size_t>(i)]));
  u.set_text(5, "0");  // stray light
  // Nonlinearity (slots 6..13, order in 14): a mildly sub-linear response P(x) = 1 - 2e-6 x.
  u.set_text(6, "1");
  u.set_text(7, "-2e-06");
  for (int i = 8; i <= 13; ++i) u.set_text(i, "0");
  u.set_text(14, "1");
  u.set_text(15, "OBP-RAMAN");
  u.set_text(16, variant.pixels == 2048 ? "USB2+H" : "USB4000");
  u.set_saturation(62000);
  return u;
}

std::array<std::uint8_t, k_reply_bytes> slot_reply(const Unit& unit, int slot) {
  std::array<std::uint8_t, k_reply_bytes> r{};
  r[0] = k_get_info;
  r[1] = static_cast<std::uint8_t>(slot);
  if (slot >= 0 && static_cast<std::size_t>(slot) < k_slots) {
    const auto& s = unit.slots[static_cast<std::size_t>(slot)];
    for (std::size_t i = 0; i < k_slot_data; ++i) r[2 + i] = s[i];
  }
  return r;
}

std::vector<std::uint8_t> dump(const Unit& unit) {
  std::vector<std::uint8_t> out;
  out.reserve(k_dump_bytes);
  for (std::size_t s = 0; s < k_slots; ++s) {
    const auto r = slot_reply(unit, static_cast<int>(s));
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

Result<Unit> unit_from_dump(const Variant& variant, std::span<const std::uint8_t> bytes, std::string_view source) {
  if (bytes.size() != k_dump_bytes)
    return fail(Errc::parse_error, std::string(source) + ": an Ocean EEPROM dump is " + std::to_string(k_dump_bytes) +
                                       " bytes (the 17-byte replies to 0x05 for slots 0-19), not " +
                                       std::to_string(bytes.size()));
  Unit u;
  u.variant = &variant;
  for (std::size_t s = 0; s < k_slots; ++s) {
    const auto* r = bytes.data() + s * k_reply_bytes;
    if (r[0] != k_get_info || r[1] != s)
      return fail(Errc::parse_error, std::string(source) + ": byte " + std::to_string(s * k_reply_bytes) + ": reply " +
                                         std::to_string(s) + " echoes " + std::to_string(r[0]) + " " +
                                         std::to_string(r[1]) + ", expected 5 " + std::to_string(s));
    for (std::size_t i = 0; i < k_slot_data; ++i) u.slots[s][i] = r[2 + i];
  }
  return u;
}

}  // namespace ramanbench::instruments::sim_ocean
