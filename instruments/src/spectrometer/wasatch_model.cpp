// Wasatch model table and EEPROM page decoder (docs/protocols.md): little-endian fields at
// fixed (page, offset) positions, as Wasatch.PY's EEPROM.py reads them.
#include "spectrometer/wasatch_model.hpp"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <utility>

namespace ramanbench::instruments {
namespace {

constexpr std::array<WasatchModel, 3> k_models{{
    {"FX2 silicon", 0x1000, false},
    {"FX2 InGaAs", 0x2000, false},
    {"ARM", 0x4000, true},
}};

template <class T>
T get(const WasatchPages& p, int page, int offset) {
  T v{};
  std::memcpy(&v, p[static_cast<std::size_t>(page)].data() + offset, sizeof(T));
  return v;
}
// EEPROM floats are f32; the fields are double.
double getf(const WasatchPages& p, int page, int offset) { return static_cast<double>(get<float>(p, page, offset)); }
std::string get_text(const WasatchPages& p, int page, int offset, int len) {
  std::string s;
  for (int i = 0; i < len; ++i) {
    const auto c = static_cast<char>(p[static_cast<std::size_t>(page)][static_cast<std::size_t>(offset + i)]);
    if (c == '\0') break;
    s += c;
  }
  return s;
}

}  // namespace

std::span<const WasatchModel> wasatch_models() { return k_models; }

const WasatchModel* find_wasatch_model(std::uint16_t product_id) {
  for (const auto& m : k_models)
    if (m.product_id == product_id) return &m;
  return nullptr;
}

Result<WasatchEeprom> decode_wasatch_eeprom(const WasatchPages& p) {
  WasatchEeprom e;
  e.format = p[0][63];
  e.model = get_text(p, 0, 0, 16);
  e.serial = get_text(p, 0, 16, 16);
  e.has_cooling = p[0][36] != 0;
  e.has_laser = p[0][38] != 0;
  if (e.format >= 10) e.feature_mask = get<std::uint16_t>(p, 0, 39);
  for (int i = 0; i < 4; ++i) e.wavelength_coeffs[static_cast<std::size_t>(i)] = getf(p, 1, i * 4);
  if (e.format >= 8) e.wavelength_coeffs[4] = getf(p, 2, 21);
  e.active_pixels = get<std::uint16_t>(p, 2, 16);
  e.excitation_nm = e.format >= 4 ? getf(p, 3, 36) : static_cast<double>(get<std::uint16_t>(p, 0, 39));
  for (int i = 0; i < 4; ++i) e.laser_power_coeffs[static_cast<std::size_t>(i)] = getf(p, 3, 12 + i * 4);
  e.max_laser_mw = getf(p, 3, 28);
  e.min_laser_mw = getf(p, 3, 32);
  if (e.format >= 5) {
    e.min_integration_ms = get<std::uint32_t>(p, 3, 40);
    e.max_integration_ms = get<std::uint32_t>(p, 3, 44);
  } else {
    e.min_integration_ms = get<std::uint16_t>(p, 2, 21);
    e.max_integration_ms = get<std::uint16_t>(p, 2, 23);
  }
  if (e.format >= 15) e.watchdog_s = get<std::uint16_t>(p, 3, 52);
  for (int i = 0; i < 3; ++i) {
    e.degc_to_dac[static_cast<std::size_t>(i)] = getf(p, 1, 16 + i * 4);
    e.adc_to_degc[static_cast<std::size_t>(i)] = getf(p, 1, 32 + i * 4);
  }
  // EEPROM.py: max_temp_degC at page 1 byte 28, min_temp_degC at byte 30; swapped back when a
  // unit stores them the wrong way round.
  e.tec_max_c = get<std::int16_t>(p, 1, 28);
  e.tec_min_c = get<std::int16_t>(p, 1, 30);
  if (e.tec_min_c > e.tec_max_c) std::swap(e.tec_min_c, e.tec_max_c);
  e.detector = get_text(p, 2, 0, 16);
  if (e.format >= 3) {
    e.startup_integration_ms = get<std::uint16_t>(p, 0, 43);
    e.startup_temp_c = get<std::int16_t>(p, 0, 45);
    e.detector_gain = get<float>(p, 0, 48);
    e.detector_offset = get<std::int16_t>(p, 0, 52);
  }
  // EEPROM.py: an unprogrammed limit (0xFFFF) means 1..60000 ms; inverted limits are swapped.
  if (e.min_integration_ms == 0xFFFF) {
    e.min_integration_ms = 1;
    e.max_integration_ms = 60000;
  }
  if (e.min_integration_ms > e.max_integration_ms) std::swap(e.min_integration_ms, e.max_integration_ms);
  if (e.active_pixels == 0 || e.active_pixels > 8192)
    return fail(Errc::parse_error, "wasatch eeprom page 2 offset 16: active pixel count " +
                                       std::to_string(e.active_pixels) + " is not plausible");
  if (!(e.min_integration_ms >= 1) || e.max_integration_ms <= e.min_integration_ms)
    return fail(Errc::parse_error, "wasatch eeprom page 3: integration limits are not plausible");
  return e;
}

bool is_series_xs(const WasatchModel& model, const WasatchEeprom& e) {
  if (!model.arm) return false;
  auto has = [](std::string text, const char* what) {
    for (auto& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return text.find(what) != std::string::npos;
  };
  return has(e.detector, "IMX") || has(e.model, "XS") || has(e.model, "SIG") || has(e.model, "MICRO");
}

std::uint16_t wasatch_gain_word(float gain) {
  const double g = static_cast<double>(gain);
  const int msb = static_cast<int>(std::round(g * 1e5) / 1e5) & 0xFF;
  const int lsb = static_cast<int>((g - msb) * 256.0) & 0xFF;
  return static_cast<std::uint16_t>((msb << 8) | lsb);
}

std::chrono::milliseconds wasatch_frame_timeout(std::chrono::milliseconds integration, bool series_xs) {
  using std::chrono::milliseconds;
  return series_xs ? integration * 8 + milliseconds(520) : integration * 2 + milliseconds(1000);
}

}  // namespace ramanbench::instruments
