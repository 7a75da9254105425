// Spectrum <-> JSON (format "ramanbench.spectrum", version 1).
#include "ramanbench/spectra/json_format.hpp"

#include <fmt/format.h>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::spectra {
namespace {

constexpr const char* k_format = "ramanbench.spectrum";
constexpr int k_format_version = 1;

Result<std::vector<double>> number_array(const nlohmann::json& j, std::string_view key, std::string_view what) {
  if (!j.is_array()) return fail(Errc::parse_error, fmt::format("{}: '{}' must be an array of numbers", what, key));
  std::vector<double> v;
  v.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) return fail(Errc::parse_error, fmt::format("{}: '{}[{}]' is not a number", what, key, i));
    v.push_back(j[i].get<double>());
  }
  return v;
}

}  // namespace

nlohmann::json to_json(const Spectrum& s, JsonContent content) {
  const Metadata& m = s.meta;
  nlohmann::json j;
  j["format"] = k_format;
  j["format_version"] = k_format_version;
  j["points"] = s.size();
  j["x_unit"] = to_string(s.x_unit);
  j["y_label"] = s.y_label;
  nlohmann::json md;
  md["title"] = m.title;
  md["sample"] = m.sample;
  md["instrument_model"] = m.instrument_model;
  md["instrument_serial"] = m.instrument_serial;
  md["integration_ms"] = m.integration_time ? nlohmann::json(m.integration_time->count()) : nlohmann::json();
  md["accumulations"] = m.accumulations;
  md["excitation_nm"] = m.excitation_nm ? nlohmann::json(*m.excitation_nm) : nlohmann::json();
  md["laser_power_mw"] = m.laser_power_mw ? nlohmann::json(*m.laser_power_mw) : nlohmann::json();
  md["detector_temperature_c"] =
      m.detector_temperature_c ? nlohmann::json(*m.detector_temperature_c) : nlohmann::json();
  md["timestamp_utc"] = m.timestamp_utc;
  md["processing"] = m.processing;
  md["software_version"] = m.software_version;
  md["wavelength_coeffs"] = m.wavelength_coeffs;
  md["extra"] = m.extra;
  j["metadata"] = std::move(md);
  nlohmann::json peaks = nlohmann::json::array();
  for (const auto& p : s.peaks) peaks.push_back({{"position", p.position}, {"height", p.height}, {"width", p.width}});
  j["peaks"] = std::move(peaks);
  if (content == JsonContent::with_data) {
    j["x"] = s.x;
    j["y"] = s.y;
  }
  return j;
}

Result<Spectrum> from_json(const nlohmann::json& j, std::string_view what) {
  if (!j.is_object()) return fail(Errc::parse_error, fmt::format("{}: top level must be a JSON object", what));
  if (j.value("format", "") != k_format)
    return fail(Errc::parse_error, fmt::format("{}: 'format' must be \"{}\"", what, k_format));
  Spectrum s;
  const auto unit = parse_x_unit(j.value("x_unit", ""));
  if (!unit) return fail(Errc::parse_error, fmt::format("{}: 'x_unit' must be pixel, nm or cm-1", what));
  s.x_unit = *unit;
  if (j.contains("y_label") && j["y_label"].is_string()) s.y_label = j["y_label"].get<std::string>();
  const auto md = j.value("metadata", nlohmann::json::object());
  if (!md.is_object()) return fail(Errc::parse_error, fmt::format("{}: 'metadata' must be an object", what));
  auto str = [&](const char* key, std::string& out) -> Result<void> {
    if (!md.contains(key) || md[key].is_null()) return {};
    if (!md[key].is_string())
      return fail(Errc::parse_error, fmt::format("{}: 'metadata.{}' must be a string", what, key));
    out = md[key].get<std::string>();
    return {};
  };
  auto num = [&](const char* key, std::optional<double>& out) -> Result<void> {
    if (!md.contains(key) || md[key].is_null()) return {};
    if (!md[key].is_number())
      return fail(Errc::parse_error, fmt::format("{}: 'metadata.{}' must be a number or null", what, key));
    out = md[key].get<double>();
    return {};
  };
  Metadata& m = s.meta;
  for (auto [key, field] : {std::pair{"title", &m.title},
                            {"sample", &m.sample},
                            {"instrument_model", &m.instrument_model},
                            {"instrument_serial", &m.instrument_serial},
                            {"timestamp_utc", &m.timestamp_utc},
                            {"software_version", &m.software_version}}) {
    if (auto r = str(key, *field); !r) return tl::unexpected(r.error());
  }
  std::optional<double> integration_ms;
  for (auto [key, field] : {std::pair{"integration_ms", &integration_ms},
                            {"excitation_nm", &m.excitation_nm},
                            {"laser_power_mw", &m.laser_power_mw},
                            {"detector_temperature_c", &m.detector_temperature_c}}) {
    if (auto r = num(key, *field); !r) return tl::unexpected(r.error());
  }
  if (integration_ms) m.integration_time = Milliseconds(*integration_ms);
  if (md.contains("accumulations")) {
    if (!md["accumulations"].is_number_integer() || md["accumulations"].get<long long>() < 1)
      return fail(Errc::parse_error, fmt::format("{}: 'metadata.accumulations' must be a positive integer", what));
    m.accumulations = md["accumulations"].get<int>();
  }
  if (md.contains("processing")) {
    const auto& p = md["processing"];
    if (!p.is_array()) return fail(Errc::parse_error, fmt::format("{}: 'metadata.processing' must be an array", what));
    for (const auto& e : p) {
      if (!e.is_string())
        return fail(Errc::parse_error, fmt::format("{}: 'metadata.processing' must hold strings", what));
      m.processing.push_back(e.get<std::string>());
    }
  }
  if (md.contains("wavelength_coeffs")) {
    auto c = number_array(md["wavelength_coeffs"], "metadata.wavelength_coeffs", what);
    if (!c) return tl::unexpected(c.error());
    m.wavelength_coeffs = std::move(*c);
  }
  if (md.contains("extra")) {
    if (!md["extra"].is_object())
      return fail(Errc::parse_error, fmt::format("{}: 'metadata.extra' must be an object", what));
    for (const auto& [k, v] : md["extra"].items()) {
      if (!v.is_string())
        return fail(Errc::parse_error, fmt::format("{}: 'metadata.extra.{}' must be a string", what, k));
      m.extra[k] = v.get<std::string>();
    }
  }
  if (j.contains("peaks")) {
    if (!j["peaks"].is_array()) return fail(Errc::parse_error, fmt::format("{}: 'peaks' must be an array", what));
    for (std::size_t i = 0; i < j["peaks"].size(); ++i) {
      const auto& p = j["peaks"][i];
      if (!p.is_object() || !p.value("position", nlohmann::json()).is_number() ||
          !p.value("height", nlohmann::json()).is_number())
        return fail(Errc::parse_error, fmt::format("{}: 'peaks[{}]' needs numeric position and height", what, i));
      s.peaks.push_back({p["position"].get<double>(), p["height"].get<double>(),
                         p.value("width", nlohmann::json(0.0)).is_number() ? p.value("width", 0.0) : 0.0});
    }
  }
  if (j.contains("x") || j.contains("y")) {
    auto x = number_array(j.value("x", nlohmann::json()), "x", what);
    if (!x) return tl::unexpected(x.error());
    auto y = number_array(j.value("y", nlohmann::json()), "y", what);
    if (!y) return tl::unexpected(y.error());
    s.x = std::move(*x);
    s.y = std::move(*y);
    if (auto v = validate(s, what); !v) return tl::unexpected(v.error());
  }
  return s;
}

Result<Spectrum> parse_json(std::string_view text, std::string_view what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax errors, and numbers out of range
    return fail(Errc::parse_error, fmt::format("{}: invalid JSON: {}", what, e.what()));
  }
  try {
    return from_json(j, what);
  } catch (const nlohmann::json::exception& e) {  // a value of the wrong JSON type
    return fail(Errc::parse_error, fmt::format("{}: {}", what, e.what()));
  }
}

Result<void> write_json(const std::filesystem::path& path, const Spectrum& s, JsonContent content) {
  // Invalid UTF-8 from a foreign file (a Latin-1 "µ") is replaced, never thrown.
  return write_file_atomic(path,
                           to_json(s, content).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

Result<Spectrum> read_json(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_json(*text, path.string());
}

}  // namespace ramanbench::spectra
