// Flat text fields <-> Metadata, used by the CSV header and JCAMP-DX labels.
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/base/text.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace ramanbench::spectra {
namespace {

std::string_view trim(std::string_view s) { return base::trim(s, " \t\r\n"); }

Result<double> number(std::string_view key, std::string_view value) {
  auto v = parse_double(value);
  if (!v) return fail(Errc::parse_error, fmt::format("metadata field '{}': '{}' is not a finite number", key, value));
  return *v;
}

}  // namespace

std::string format_double(double v) { return fmt::format("{}", v); }

std::optional<double> parse_double(std::string_view text) {
  text = trim(text);
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<Field> metadata_to_fields(const Spectrum& s) {
  const Metadata& m = s.meta;
  std::vector<Field> f;
  f.emplace_back("x_unit", std::string(to_string(s.x_unit)));
  f.emplace_back("y_label", s.y_label);
  if (!m.title.empty()) f.emplace_back("title", m.title);
  if (!m.sample.empty()) f.emplace_back("sample", m.sample);
  if (!m.instrument_model.empty()) f.emplace_back("instrument_model", m.instrument_model);
  if (!m.instrument_serial.empty()) f.emplace_back("instrument_serial", m.instrument_serial);
  if (m.integration_time) f.emplace_back("integration_ms", format_double(m.integration_time->count()));
  f.emplace_back("accumulations", std::to_string(m.accumulations));
  if (m.excitation_nm) f.emplace_back("excitation_nm", format_double(*m.excitation_nm));
  if (m.laser_power_mw) f.emplace_back("laser_power_mw", format_double(*m.laser_power_mw));
  if (m.detector_temperature_c) f.emplace_back("detector_temperature_c", format_double(*m.detector_temperature_c));
  if (!m.timestamp_utc.empty()) f.emplace_back("timestamp_utc", m.timestamp_utc);
  if (!m.processing.empty())
    f.emplace_back("processing",
                   nlohmann::json(m.processing).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (!m.software_version.empty()) f.emplace_back("software_version", m.software_version);
  if (!m.wavelength_coeffs.empty()) {
    std::string c;
    for (double v : m.wavelength_coeffs) c += (c.empty() ? "" : " ") + format_double(v);
    f.emplace_back("wavelength_coeffs", c);
  }
  for (const auto& [k, v] : m.extra) f.emplace_back("extra." + k, v);
  return f;
}

Result<void> apply_field(Spectrum& s, std::string_view key, std::string_view raw) {
  const std::string_view value = trim(raw);
  Metadata& m = s.meta;
  if (key == "x_unit") {
    auto u = parse_x_unit(value);
    if (!u) return fail(Errc::parse_error, fmt::format("metadata field 'x_unit': unknown unit '{}'", value));
    s.x_unit = *u;
  } else if (key == "y_label") {
    s.y_label = value;
  } else if (key == "title") {
    m.title = value;
  } else if (key == "sample") {
    m.sample = value;
  } else if (key == "instrument_model") {
    m.instrument_model = value;
  } else if (key == "instrument_serial") {
    m.instrument_serial = value;
  } else if (key == "integration_ms") {
    auto v = number(key, value);
    if (!v) return tl::unexpected(v.error());
    m.integration_time = Milliseconds(*v);
  } else if (key == "accumulations") {
    int n = 0;
    const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec != std::errc() || p != value.data() + value.size() || n < 1)
      return fail(Errc::parse_error,
                  fmt::format("metadata field 'accumulations': '{}' is not a positive integer", value));
    m.accumulations = n;
  } else if (key == "excitation_nm" || key == "laser_power_mw" || key == "detector_temperature_c") {
    auto v = number(key, value);
    if (!v) return tl::unexpected(v.error());
    (key == "excitation_nm"    ? m.excitation_nm
     : key == "laser_power_mw" ? m.laser_power_mw
                               : m.detector_temperature_c) = *v;
  } else if (key == "timestamp_utc") {
    m.timestamp_utc = value;
  } else if (key == "processing") {
    auto j = nlohmann::json::parse(value, nullptr, /*allow_exceptions=*/false);
    if (!j.is_array()) return fail(Errc::parse_error, "metadata field 'processing': expected a JSON array of strings");
    m.processing.clear();
    for (const auto& e : j) {
      if (!e.is_string())
        return fail(Errc::parse_error, "metadata field 'processing': expected a JSON array of strings");
      m.processing.push_back(e.get<std::string>());
    }
  } else if (key == "software_version") {
    m.software_version = value;
  } else if (key == "wavelength_coeffs") {
    m.wavelength_coeffs.clear();
    std::string_view rest = value;
    while (!rest.empty()) {
      const auto sp = rest.find_first_of(" \t,");
      const std::string_view tok = rest.substr(0, sp);
      if (!tok.empty()) {
        auto v = number(key, tok);
        if (!v) return tl::unexpected(v.error());
        m.wavelength_coeffs.push_back(*v);
      }
      if (sp == std::string_view::npos) break;
      rest.remove_prefix(sp + 1);
    }
  } else if (key.starts_with("extra.")) {
    m.extra[std::string(key.substr(6))] = value;
  } else {
    m.extra[std::string(key)] = value;
  }
  return {};
}

}  // namespace ramanbench::spectra
