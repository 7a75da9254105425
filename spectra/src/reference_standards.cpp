// Loaders for the x-calibration reference data: emission-line CSV and Raman-shift standards JSON.
#include "ramanbench/spectra/reference_standards.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reference_io.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::spectra {
namespace {

using base::trim;

// Splits one CSV record; double quotes protect commas ("" is a literal quote).
std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (auto& f : fields) f = std::string(trim(f));
  return fields;
}

bool parse_number(std::string_view text, double& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

Result<double> json_number(const nlohmann::json& j, const char* key, std::string_view where) {
  if (!j.contains(key) || !j[key].is_number())
    return fail(Errc::parse_error, fmt::format("{}: '{}' must be a number", where, key));
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) return fail(Errc::parse_error, fmt::format("{}: '{}' is not finite", where, key));
  return v;
}

Result<std::string> json_string(const nlohmann::json& j, const char* key, std::string_view where, bool required) {
  if (!j.contains(key)) {
    if (required) return fail(Errc::parse_error, fmt::format("{}: '{}' is missing", where, key));
    return std::string();
  }
  if (!j[key].is_string()) return fail(Errc::parse_error, fmt::format("{}: '{}' must be a string", where, key));
  return j[key].get<std::string>();
}

Result<ReferenceStandard> parse_standard(const nlohmann::json& j, std::string_view where) {
  if (!j.is_object()) return fail(Errc::parse_error, fmt::format("{}: must be an object", where));
  ReferenceStandard s;
  auto name = json_string(j, "name", where, true);
  if (!name) return tl::unexpected(name.error());
  if (name->empty()) return fail(Errc::parse_error, fmt::format("{}: 'name' is empty", where));
  s.name = *name;
  for (auto [key, out] : {std::pair{"display_name", &s.display_name}, std::pair{"source", &s.source}}) {
    auto v = json_string(j, key, where, false);
    if (!v) return tl::unexpected(v.error());
    *out = *v;
  }
  if (j.contains("aliases")) {
    if (!j["aliases"].is_array()) return fail(Errc::parse_error, fmt::format("{}: 'aliases' must be an array", where));
    for (const auto& a : j["aliases"]) {
      if (!a.is_string()) return fail(Errc::parse_error, fmt::format("{}: 'aliases' must hold strings", where));
      s.aliases.push_back(a.get<std::string>());
    }
  }
  if (!j.contains("bands") || !j["bands"].is_array() || j["bands"].empty())
    return fail(Errc::parse_error, fmt::format("{}: 'bands' must be a non-empty array", where));
  for (std::size_t i = 0; i < j["bands"].size(); ++i) {
    const auto& b = j["bands"][i];
    const std::string bwhere = fmt::format("{}.bands[{}]", where, i);
    if (!b.is_object()) return fail(Errc::parse_error, fmt::format("{}: must be an object", bwhere));
    ReferenceBand band;
    auto shift = json_number(b, "shift_cm1", bwhere);
    if (!shift) return tl::unexpected(shift.error());
    band.shift_cm1 = *shift;
    if (b.contains("relative_intensity")) {
      auto ri = json_number(b, "relative_intensity", bwhere);
      if (!ri) return tl::unexpected(ri.error());
      band.relative_intensity = *ri;
    }
    if (b.contains("primary")) {
      if (!b["primary"].is_boolean())
        return fail(Errc::parse_error, fmt::format("{}: 'primary' must be true or false", bwhere));
      band.primary = b["primary"].get<bool>();
    }
    s.bands.push_back(band);
  }
  std::sort(s.bands.begin(), s.bands.end(),
            [](const ReferenceBand& a, const ReferenceBand& b) { return a.shift_cm1 < b.shift_cm1; });
  return s;
}

}  // namespace

const ReferenceBand& ReferenceStandard::primary_band() const {
  // Bands are never empty for a parsed standard; a default-constructed one is a programmer error.
  const auto primary = std::find_if(bands.begin(), bands.end(), [](const ReferenceBand& b) { return b.primary; });
  if (primary != bands.end()) return *primary;
  return *std::max_element(bands.begin(), bands.end(), [](const ReferenceBand& a, const ReferenceBand& b) {
    return a.relative_intensity < b.relative_intensity;
  });
}

Result<std::vector<EmissionLine>> parse_emission_lines(std::string_view csv_text, std::string_view what) {
  std::vector<EmissionLine> lines;
  int wl_col = -1, int_col = -1, src_col = -1;
  bool have_header = false;
  std::size_t line_no = 0;
  while (!csv_text.empty()) {
    const auto nl = csv_text.find('\n');
    const std::string_view raw = csv_text.substr(0, nl);
    csv_text = nl == std::string_view::npos ? std::string_view() : csv_text.substr(nl + 1);
    ++line_no;
    const auto line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split_csv(line);
    if (!have_header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c] == "wavelength_nm_air") wl_col = static_cast<int>(c);
        if (fields[c] == "relative_intensity") int_col = static_cast<int>(c);
        if (fields[c] == "source") src_col = static_cast<int>(c);
      }
      if (wl_col < 0)
        return fail(Errc::parse_error,
                    fmt::format("{}:{}: header must name a 'wavelength_nm_air' column", what, line_no));
      have_header = true;
      continue;
    }
    EmissionLine e;
    const auto col = [&](int c) -> std::string_view {
      return c >= 0 && static_cast<std::size_t>(c) < fields.size()
                 ? std::string_view(fields[static_cast<std::size_t>(c)])
                 : std::string_view();
    };
    if (!parse_number(col(wl_col), e.wavelength_nm_air) || !(e.wavelength_nm_air > 0))
      return fail(Errc::parse_error, fmt::format("{}:{}: 'wavelength_nm_air' must be a positive number, got '{}'", what,
                                                 line_no, col(wl_col)));
    if (int_col >= 0 && !col(int_col).empty()) {
      if (!parse_number(col(int_col), e.relative_intensity) || e.relative_intensity < 0)
        return fail(Errc::parse_error, fmt::format("{}:{}: 'relative_intensity' must be a number >= 0, got '{}'", what,
                                                   line_no, col(int_col)));
    }
    e.source = std::string(col(src_col));
    lines.push_back(std::move(e));
  }
  if (!have_header) return fail(Errc::parse_error, fmt::format("{}: no header line", what));
  if (lines.empty()) return fail(Errc::parse_error, fmt::format("{}: no lines", what));
  std::sort(lines.begin(), lines.end(),
            [](const EmissionLine& a, const EmissionLine& b) { return a.wavelength_nm_air < b.wavelength_nm_air; });
  return lines;
}

Result<std::vector<EmissionLine>> load_emission_lines(const std::filesystem::path& csv_file) {
  auto text = xcal_detail::read_text_file(csv_file);
  if (!text) return tl::unexpected(text.error());
  return parse_emission_lines(*text, csv_file.string());
}

Result<std::vector<ReferenceStandard>> parse_reference_standards(std::string_view json_text, std::string_view what) {
  const auto j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return fail(Errc::parse_error, fmt::format("{}: not valid JSON", what));
  if (!j.is_object() || !j.contains("standards") || !j["standards"].is_array())
    return fail(Errc::parse_error, fmt::format("{}: top level must be an object with a 'standards' array", what));
  std::vector<ReferenceStandard> out;
  for (std::size_t i = 0; i < j["standards"].size(); ++i) {
    auto s = parse_standard(j["standards"][i], fmt::format("{}: standards[{}]", what, i));
    if (!s) return tl::unexpected(s.error());
    out.push_back(std::move(*s));
  }
  return out;
}

Result<std::vector<ReferenceStandard>> load_reference_standards(const std::filesystem::path& json_file) {
  auto text = xcal_detail::read_text_file(json_file);
  if (!text) return tl::unexpected(text.error());
  return parse_reference_standards(*text, json_file.string());
}

Result<ReferenceStandard> find_standard(std::span<const ReferenceStandard> standards, std::string_view name) {
  const std::string key = xcal_detail::normalise_name(name);
  std::string known;
  for (const auto& s : standards) {
    if (xcal_detail::normalise_name(s.name) == key) return s;
    for (const auto& a : s.aliases)
      if (xcal_detail::normalise_name(a) == key) return s;
    known += known.empty() ? s.name : ", " + s.name;
  }
  return fail(Errc::invalid_argument,
              fmt::format("standard: unknown reference standard '{}' (known: {})", name, known));
}

std::vector<EmissionLine> lines_in_range(std::span<const EmissionLine> lines, double min_nm, double max_nm) {
  std::vector<EmissionLine> out;
  for (const auto& l : lines)
    if (l.wavelength_nm_air >= min_nm && l.wavelength_nm_air <= max_nm) out.push_back(l);
  return out;
}

}  // namespace ramanbench::spectra
