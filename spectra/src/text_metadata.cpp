// Maps the header keys of each text flavour onto Metadata fields.
#include "text_metadata.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "csv_header.hpp"

namespace ramanbench::spectra::text {
namespace {

enum class Target {
  title,
  sample,
  model,
  serial,
  integration,
  accumulations,
  excitation,
  power,
  temperature,
  timestamp,
  x_unit,
  y_label
};

struct Rule {
  std::string_view key;  // normalised: lower case, '_' as blank, single blanks
  Target target;
  double ms_per_unit = 1;  // integration times written without a unit
  bool any_flavour = true;
  Flavour only = Flavour::generic;
};

constexpr Rule only(std::string_view key, Target t, Flavour f, double ms_per_unit = 1) {
  return {key, t, ms_per_unit, false, f};
}

// The spellings found in the files we read plus our own field names; units in a key name
// ("(s)", "(ms)") give the scale of a bare number.
constexpr std::array kRules = {
    Rule{"title", Target::title},
    only("label", Target::title, Flavour::enlighten),
    Rule{"sample", Target::sample},
    Rule{"sample name", Target::sample},
    Rule{"substance", Target::sample},
    only("names", Target::sample, Flavour::rruff),
    Rule{"model", Target::model},
    Rule{"model name", Target::model},
    Rule{"instrument model", Target::model},
    Rule{"instrument", Target::model},
    Rule{"spectrometer", Target::model},
    Rule{"serial", Target::serial},
    Rule{"serial number", Target::serial},
    Rule{"instrument serial", Target::serial},
    Rule{"integration ms", Target::integration},
    Rule{"integration time", Target::integration},
    Rule{"integration time (ms)", Target::integration},
    Rule{"integration time ms", Target::integration},
    Rule{"intigration times(ms)", Target::integration},
    Rule{"integration times(ms)", Target::integration},
    Rule{"integration time (s)", Target::integration, 1000},
    Rule{"acq. time (s)", Target::integration, 1000},
    only("exposure", Target::integration, Flavour::jasco, 1000),
    Rule{"exposure time (s)", Target::integration, 1000},
    Rule{"accumulations", Target::accumulations},
    Rule{"accumulation", Target::accumulations},
    Rule{"average number", Target::accumulations},
    Rule{"scan averaging", Target::accumulations},
    Rule{"excitation nm", Target::excitation},
    Rule{"excitation wavelength", Target::excitation},
    Rule{"laser wavelength", Target::excitation},
    Rule{"laser wavelength (nm)", Target::excitation},
    Rule{"laser (nm)", Target::excitation},
    Rule{"laser", Target::excitation},
    Rule{"laser power mw", Target::power},
    Rule{"laser power", Target::power},
    Rule{"laser power (mw)", Target::power},
    Rule{"detector temperature c", Target::temperature},
    Rule{"detector temperature", Target::temperature},
    Rule{"detector temperature (°c)", Target::temperature},
    Rule{"ccd temperature", Target::temperature},
    only("temperature", Target::temperature, Flavour::enlighten),  // elsewhere it may be the sample's
    Rule{"timestamp utc", Target::timestamp},
    Rule{"timestamp", Target::timestamp},
    Rule{"date", Target::timestamp},
    Rule{"acquired", Target::timestamp},
    Rule{"date time", Target::timestamp},
    Rule{"x unit", Target::x_unit},
    Rule{"xunits", Target::x_unit},
    Rule{"y label", Target::y_label},
    Rule{"yunits", Target::y_label},
};

std::string normalise_key(std::string_view key) {
  std::string out;
  for (char c : trim(key)) {
    const char l = (c == '_' || c == '\t') ? ' ' : (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    if (l == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += l;
  }
  return out;
}

const Rule* find_rule(Flavour f, std::string_view key) {
  for (const Rule& r : kRules)
    if (r.key == key && (r.any_flavour || r.only == f)) return &r;
  return nullptr;
}

bool is_one_of(std::string_view unit, std::initializer_list<std::string_view> units) {
  return std::find(units.begin(), units.end(), unit) != units.end();
}

bool apply_rule(const Rule& r, std::string_view value, bool decimal_comma, Spectrum& s) {
  Metadata& m = s.meta;
  value = trim(value);
  if (value.empty()) return false;
  const auto q = parse_quantity(value, decimal_comma);
  switch (r.target) {
    case Target::title: m.title = value; return true;
    case Target::sample: m.sample = value; return true;
    case Target::model: m.instrument_model = value; return true;
    case Target::serial: m.instrument_serial = value; return true;
    case Target::y_label: s.y_label = value; return true;
    case Target::x_unit: {
      const auto u = parse_x_unit(value);
      if (u) s.x_unit = *u;
      return u.has_value();
    }
    case Target::timestamp: {
      auto t = normalise_timestamp(value);
      if (t) m.timestamp_utc = std::move(*t);
      return t.has_value();
    }
    case Target::accumulations: {
      const auto n = parse_count(value);
      if (!n || *n < 1 || *n > INT_MAX) return false;
      m.accumulations = static_cast<int>(*n);
      return true;
    }
    case Target::integration: {
      if (!q || q->value < 0) return false;
      double scale = 0;
      if (q->unit.empty())
        scale = r.ms_per_unit;
      else if (is_one_of(q->unit, {"ms", "msec"}))
        scale = 1;
      else if (is_one_of(q->unit, {"s", "sec", "secs", "second", "seconds"}))
        scale = 1000;
      else if (is_one_of(q->unit, {"min", "minutes"}))
        scale = 60000;
      else if (is_one_of(q->unit, {"us", "µs"}))
        scale = 1e-3;
      else
        return false;
      if (!std::isfinite(q->value * scale)) return false;
      m.integration_time = Milliseconds(q->value * scale);
      return true;
    }
    case Target::excitation:
      if (!q || !(q->value > 0) || !is_one_of(q->unit, {"", "nm"})) return false;
      m.excitation_nm = q->value;
      return true;
    case Target::power:
      if (!q || q->value < 0 || !is_one_of(q->unit, {"", "mw"})) return false;
      m.laser_power_mw = q->value;
      return true;
    case Target::temperature:
      if (!q || !is_one_of(q->unit, {"", "c", "°c", "degc", "deg c", "celsius"})) return false;
      m.detector_temperature_c = q->value;
      return true;
  }
  return false;
}

// Index of a pixel->nm coefficient key: BWTek "coefs_a0".."coefs_a3", ENLIGHTEN "CCD C0"..
std::optional<std::size_t> coefficient_index(Flavour f, std::string_view norm) {
  const std::string_view prefix = f == Flavour::bwtek ? "coefs a" : f == Flavour::enlighten ? "ccd c" : "";
  if (prefix.empty() || !norm.starts_with(prefix)) return std::nullopt;
  const auto n = parse_count(norm.substr(prefix.size()));
  if (!n || *n > 9 || norm.size() != prefix.size() + 1) return std::nullopt;
  return static_cast<std::size_t>(*n);
}

// JASCO writes DATE as YY/MM/DD (the JCAMP-DX 4.24 convention it follows) and TIME apart.
std::optional<std::string> jasco_timestamp(std::string_view date, std::string_view time) {
  date = trim(date);
  time = trim(time);
  const auto all_digits = [](std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (date.size() != 8 || date[2] != '/' || date[5] != '/' || !all_digits(date.substr(0, 2)) ||
      !all_digits(date.substr(3, 2)) || !all_digits(date.substr(6, 2)))
    return std::nullopt;
  const int yy = (date[0] - '0') * 10 + (date[1] - '0');
  auto ts = normalise_timestamp(
      fmt::format("{}-{}-{} {}", yy < 70 ? 2000 + yy : 1900 + yy, date.substr(3, 2), date.substr(6, 2), time));
  return ts;
}

// wavelength_coeffs map this spectrum's pixel axis to nm, so the header's polynomial only
// becomes them when the rows are the detector's pixels: always for BWTek (pixel_num is
// checked against the rows), for ENLIGHTEN only when "Pixel Count" equals the row count
// (its library spectra are resampled to a 1 cm-1 grid and their Pixel column is an index).
bool coefficients_describe_rows(const TableParse& p) {
  if (p.flavour != Flavour::enlighten) return true;
  for (const Field& f : p.table.header_fields)
    if (normalise_key(f.first) == "pixel count") {
      const auto n = parse_count(f.second);
      return n && static_cast<std::size_t>(*n) == p.table.row_lines.size();
    }
  return false;
}

}  // namespace

Result<void> apply_header_metadata(const TableParse& p, std::string_view what, Spectrum& s) {
  const auto& fields = p.table.header_fields;
  if (p.flavour == Flavour::ramanbench) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields[i].first == csv::kPointsKey) continue;
      if (auto r = apply_field(s, fields[i].first, fields[i].second); !r)
        return fail(Errc::parse_error, fmt::format("{}:{}: {}", what, p.field_lines[i], r.error().message));
    }
    return {};
  }
  std::vector<std::pair<std::size_t, const Field*>> coeffs;
  const Field* jasco_date = nullptr;
  const Field* jasco_time = nullptr;
  for (const Field& f : fields) {
    const std::string norm = normalise_key(f.first);
    if (const auto k = coefficient_index(p.flavour, norm)) {
      coeffs.emplace_back(*k, &f);
      continue;
    }
    if (p.flavour == Flavour::jasco && (norm == "date" || norm == "time")) {
      (norm == "date" ? jasco_date : jasco_time) = &f;
      continue;
    }
    const Rule* rule = find_rule(p.flavour, norm);
    if (rule && apply_rule(*rule, f.second, p.syntax.decimal_comma, s)) continue;
    s.meta.extra[f.first] = f.second;
  }
  // Coefficients only as a complete, numeric series c0..cN; anything less stays as text.
  std::vector<std::optional<double>> c(coeffs.size());
  bool series = !coeffs.empty() && coefficients_describe_rows(p);
  for (const auto& [k, f] : coeffs) {
    const auto q = parse_quantity(f->second, p.syntax.decimal_comma);
    if (k >= c.size() || c[k] || !q || !q->unit.empty()) {
      series = false;
      break;
    }
    c[k] = q->value;
  }
  if (series) {
    s.meta.wavelength_coeffs.clear();
    for (const auto& v : c) s.meta.wavelength_coeffs.push_back(*v);
  } else {
    for (const auto& [k, f] : coeffs) s.meta.extra[f->first] = f->second;
  }
  if (jasco_date || jasco_time) {
    auto ts = jasco_date && jasco_time ? jasco_timestamp(jasco_date->second, jasco_time->second) : std::nullopt;
    if (ts) {
      s.meta.timestamp_utc = std::move(*ts);
    } else {
      if (jasco_date) s.meta.extra[jasco_date->first] = jasco_date->second;
      if (jasco_time) s.meta.extra[jasco_time->first] = jasco_time->second;
    }
  }
  return {};
}

std::optional<XUnit> unit_from_column_name(std::string_view name) {
  const std::string n = lower(trim(name));
  if (n.empty()) return std::nullopt;
  if (auto u = parse_x_unit(n)) return u;
  const auto has = [&](std::string_view s) { return n.find(s) != std::string::npos; };
  if (has("raman shift") || has("raman_shift") || has("ramanshift") || has("wavenumber") || has("shift") ||
      has("cm-1") || has("cm^-1") || has("1/cm") || has("cm1") || has("cm⁻¹"))
    return XUnit::raman_shift_cm1;
  if (has("wavelength") || has("(nm)") || has("[nm]") || n.ends_with("_nm") || n.ends_with(" nm"))
    return XUnit::wavelength_nm;
  if (has("pixel") || n == "px" || n == "channel" || n == "index") return XUnit::pixel;
  return std::nullopt;
}

std::optional<std::string> normalise_timestamp(std::string_view text) {
  const std::string_view t = trim(text);
  const auto digits = [&](std::size_t pos, std::size_t n) {
    if (pos + n > t.size()) return false;
    for (std::size_t i = pos; i < pos + n; ++i)
      if (t[i] < '0' || t[i] > '9') return false;
    return true;
  };
  // After the date: HH:MM, then only the characters of seconds, fractions and a zone.
  const auto time_ok = [&](std::size_t pos) {
    if (!digits(pos, 2) || pos + 2 >= t.size() || t[pos + 2] != ':' || !digits(pos + 3, 2)) return false;
    return std::all_of(t.begin() + static_cast<std::ptrdiff_t>(pos), t.end(), [](char c) {
      return (c >= '0' && c <= '9') || c == ':' || c == '.' || c == '+' || c == '-' || c == 'Z';
    });
  };
  if (digits(0, 4) && t.size() >= 10 && t[4] == '-' && digits(5, 2) && t[7] == '-' && digits(8, 2)) {
    if (t.size() == 10) return std::string(t);
    if ((t[10] == ' ' || t[10] == 'T') && time_ok(11)) {
      std::string out(t);
      out[10] = 'T';
      return out;
    }
    return std::nullopt;
  }
  if (digits(0, 2) && t.size() >= 10 && t[2] == '.' && digits(3, 2) && t[5] == '.' && digits(6, 4)) {
    std::string out = fmt::format("{}-{}-{}", t.substr(6, 4), t.substr(3, 2), t.substr(0, 2));
    if (t.size() == 10) return out;
    if (t[10] == ' ' && time_ok(11)) return out + "T" + std::string(t.substr(11));
  }
  return std::nullopt;
}

}  // namespace ramanbench::spectra::text
