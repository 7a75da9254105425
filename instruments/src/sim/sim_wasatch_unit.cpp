// The simulator's Wasatch EEPROM image (sim_wasatch_unit.hpp cites Wasatch.PY EEPROM.py).
#include "ramanbench/instruments/sim_wasatch_unit.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

namespace ramanbench::instruments::sim_wasatch {
namespace {

using Page = std::array<std::uint8_t, k_page_bytes>;

// EEPROM.py packs with struct.pack_into and no byte-order prefix: little-endian on the hosts
// Wasatch.PY runs on, which is how the units store them.
template <class T>
void pack(std::vector<Page>& pages, int page, int offset, T value) {
  std::uint8_t raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i)
    pages[static_cast<std::size_t>(page)][static_cast<std::size_t>(offset) + i] = raw[i];
}
template <class T>
T unpack(const std::vector<Page>& pages, int page, int offset) {
  std::uint8_t raw[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i)
    raw[i] = pages[static_cast<std::size_t>(page)][static_cast<std::size_t>(offset) + i];
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}
void pack_text(std::vector<Page>& pages, int page, int offset, int length, const std::string& s) {
  for (int i = 0; i < length; ++i)
    pages[static_cast<std::size_t>(page)][static_cast<std::size_t>(offset + i)] =
        i < static_cast<int>(s.size()) ? static_cast<std::uint8_t>(s[static_cast<std::size_t>(i)]) : 0;
}
std::string unpack_text(const std::vector<Page>& pages, int page, int offset, int length) {
  std::string s;
  for (int i = 0; i < length; ++i) {
    const auto c = pages[static_cast<std::size_t>(page)][static_cast<std::size_t>(offset + i)];
    if (c == 0) break;
    s += static_cast<char>(c);
  }
  return s;
}
std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<Page> encode_pages(const Fields& f) {
  std::vector<Page> p(8, Page{});
  // page 0
  pack_text(p, 0, 0, 16, f.model);
  pack_text(p, 0, 16, 16, f.serial_number);
  pack<std::uint8_t>(p, 0, 36, f.has_cooling ? 1 : 0);
  pack<std::uint8_t>(p, 0, 38, f.has_laser ? 1 : 0);
  pack<std::uint16_t>(p, 0, 39, f.feature_mask);
  pack<std::uint16_t>(p, 0, 43, f.startup_integration_time_ms);
  pack<std::int16_t>(p, 0, 45, f.startup_temp_degC);
  pack<std::uint8_t>(p, 0, 47, f.startup_triggering_scheme);
  pack<float>(p, 0, 48, f.detector_gain);
  pack<std::int16_t>(p, 0, 52, f.detector_offset);
  pack<std::uint8_t>(p, 0, 63, f.format);
  // page 1
  for (int i = 0; i < 4; ++i) pack<float>(p, 1, i * 4, f.wavecal[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) pack<float>(p, 1, 16 + i * 4, f.degC_to_dac[static_cast<std::size_t>(i)]);
  pack<std::int16_t>(p, 1, 28, f.max_temp_degC);
  pack<std::int16_t>(p, 1, 30, f.min_temp_degC);
  for (int i = 0; i < 3; ++i) pack<float>(p, 1, 32 + i * 4, f.adc_to_degC[static_cast<std::size_t>(i)]);
  // page 2
  pack_text(p, 2, 0, 16, f.detector);
  pack<std::uint16_t>(p, 2, 16, f.active_pixels_horizontal);
  pack<float>(p, 2, 21, f.wavecal[4]);
  // page 3
  for (int i = 0; i < 4; ++i) pack<float>(p, 3, 12 + i * 4, f.laser_power[static_cast<std::size_t>(i)]);
  pack<float>(p, 3, 28, f.max_laser_power_mW);
  pack<float>(p, 3, 32, f.min_laser_power_mW);
  pack<float>(p, 3, 36, f.excitation_nm);
  pack<std::uint32_t>(p, 3, 40, f.min_integration_time_ms);
  pack<std::uint32_t>(p, 3, 44, f.max_integration_time_ms);
  pack<std::uint16_t>(p, 3, 52, f.laser_watchdog_sec);
  // page 5: no bad pixels (-1 marks an unused entry)
  for (int i = 0; i < 15; ++i) pack<std::int16_t>(p, 5, i * 2, -1);
  return p;
}

Fields Unit::fields() const {
  Fields f;
  f.model = unpack_text(pages, 0, 0, 16);
  f.serial_number = unpack_text(pages, 0, 16, 16);
  f.has_cooling = pages[0][36] != 0;
  f.has_laser = pages[0][38] != 0;
  f.feature_mask = unpack<std::uint16_t>(pages, 0, 39);
  f.startup_integration_time_ms = unpack<std::uint16_t>(pages, 0, 43);
  f.startup_temp_degC = unpack<std::int16_t>(pages, 0, 45);
  f.startup_triggering_scheme = pages[0][47];
  f.detector_gain = unpack<float>(pages, 0, 48);
  f.detector_offset = unpack<std::int16_t>(pages, 0, 52);
  f.format = pages[0][63];
  for (int i = 0; i < 4; ++i) f.wavecal[static_cast<std::size_t>(i)] = unpack<float>(pages, 1, i * 4);
  for (int i = 0; i < 3; ++i) f.degC_to_dac[static_cast<std::size_t>(i)] = unpack<float>(pages, 1, 16 + i * 4);
  f.max_temp_degC = unpack<std::int16_t>(pages, 1, 28);
  f.min_temp_degC = unpack<std::int16_t>(pages, 1, 30);
  for (int i = 0; i < 3; ++i) f.adc_to_degC[static_cast<std::size_t>(i)] = unpack<float>(pages, 1, 32 + i * 4);
  f.detector = unpack_text(pages, 2, 0, 16);
  f.active_pixels_horizontal = unpack<std::uint16_t>(pages, 2, 16);
  f.wavecal[4] = f.format >= 8 ? unpack<float>(pages, 2, 21) : 0.0f;
  for (int i = 0; i < 4; ++i) f.laser_power[static_cast<std::size_t>(i)] = unpack<float>(pages, 3, 12 + i * 4);
  f.max_laser_power_mW = unpack<float>(pages, 3, 28);
  f.min_laser_power_mW = unpack<float>(pages, 3, 32);
  f.excitation_nm =
      f.format >= 4 ? unpack<float>(pages, 3, 36) : static_cast<float>(unpack<std::uint16_t>(pages, 0, 39));
  if (f.format >= 5) {
    f.min_integration_time_ms = unpack<std::uint32_t>(pages, 3, 40);
    f.max_integration_time_ms = unpack<std::uint32_t>(pages, 3, 44);
  }
  if (f.format >= 15) f.laser_watchdog_sec = unpack<std::uint16_t>(pages, 3, 52);
  return f;
}

bool Unit::xs() const {
  if (!arm()) return false;
  const Fields f = fields();
  const std::string model = upper(f.model), detector = upper(f.detector);
  return detector.find("IMX") != std::string::npos || model.find("XS") != std::string::npos ||
         model.find("SIG") != std::string::npos || model.find("MICRO") != std::string::npos;
}

Fields wasatch_785_fields() {
  Fields f;
  f.model = "WP-785";
  f.serial_number = "WP-00887";
  f.has_cooling = true;
  f.has_laser = true;
  f.feature_mask = 0x0040;  // has_interlock_feedback
  f.startup_integration_time_ms = 10;
  f.startup_temp_degC = 15;
  f.detector_gain = 1.9f;
  f.detector_offset = -12;
  f.wavecal = {772.25f, 0.2004f, -1.006e-6f, -2.366e-8f, 0.0f};
  // DAC = 4095 - 136 T; T = 66 - 0.016 ADC
  f.degC_to_dac = {4095.0f, -136.0f, 0.0f};
  f.adc_to_degC = {66.0f, -0.016f, 0.0f};
  f.max_temp_degC = 20;
  f.min_temp_degC = 10;
  f.detector = "S10141";
  f.active_pixels_horizontal = 1024;
  f.laser_power = {0.0f, 100.0f / 450.0f, 0.0f, 0.0f};
  f.max_laser_power_mW = 450;
  f.min_laser_power_mW = 1;
  f.excitation_nm = 785;
  f.min_integration_time_ms = 3;
  f.max_integration_time_ms = 60000;
  f.laser_watchdog_sec = 10;
  f.format = 18;
  return f;
}

Unit make_unit(const Fields& f, std::uint16_t product_id) { return Unit{product_id, encode_pages(f)}; }

std::vector<std::uint8_t> dump(const Unit& unit) {
  std::vector<std::uint8_t> out;
  for (const auto& p : unit.pages) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Result<Unit> unit_from_dump(std::span<const std::uint8_t> bytes, std::uint16_t product_id, std::string_view source) {
  if (bytes.size() != 8 * k_page_bytes && bytes.size() != 9 * k_page_bytes)
    return fail(Errc::parse_error, std::string(source) +
                                       ": a Wasatch EEPROM dump is 512 bytes (pages 0-7) or 576 (pages 0-8), not " +
                                       std::to_string(bytes.size()));
  Unit u;
  u.product_id = product_id;
  u.pages.resize(bytes.size() / k_page_bytes);
  for (std::size_t i = 0; i < u.pages.size(); ++i)
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(i * k_page_bytes), k_page_bytes, u.pages[i].begin());
  const Fields f = u.fields();
  if (f.active_pixels_horizontal == 0 || f.active_pixels_horizontal > 8192)
    return fail(Errc::parse_error, std::string(source) +
                                       ": page 2 bytes 16-17: " + std::to_string(f.active_pixels_horizontal) +
                                       " active pixels is not a Wasatch detector");
  return u;
}

std::uint16_t gain_to_wire(float gain) {
  // FeatureIdentificationDevice.py float_to_uint16: MSB the integer part, LSB 256ths.
  // msb = int(round(gain, 5)) & 0xff: rounded to 5 decimals, then truncated.
  const int msb = static_cast<int>(std::round(static_cast<double>(gain) * 1e5) / 1e5) & 0xFF;
  const int lsb = static_cast<int>((static_cast<double>(gain) - msb) * 256.0) & 0xFF;
  return static_cast<std::uint16_t>((msb << 8) | lsb);
}

float gain_from_wire(std::uint16_t wire) {
  return static_cast<float>((wire >> 8) & 0xFF) + static_cast<float>(wire & 0xFF) / 256.0f;
}

}  // namespace ramanbench::instruments::sim_wasatch
