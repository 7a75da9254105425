// parse_text / read_text: a parsed text table -> one Spectrum (column choice, x unit,
// metadata, and the invariants every processing stage relies on).
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "text_metadata.hpp"
#include "text_table.hpp"

namespace ramanbench::spectra {
namespace {

using text::TableParse;

std::string column_list(const TextTable& t) {
  std::string out;
  for (const auto& n : t.column_names) {
    if (n.empty()) continue;
    out += (out.empty() ? "'" : ", '") + text::excerpt(n) + "'";
  }
  return out.empty() ? "the file names no columns" : "columns: " + out;
}

Result<std::size_t> resolve_column(const TableParse& p, const ColumnRef& ref,
                                   std::span<const std::string_view> defaults, std::size_t fallback,
                                   std::string_view what, std::string_view axis) {
  const TextTable& t = p.table;
  const std::size_t line = p.names_line != 0 ? p.names_line : t.row_lines.front();
  const auto find = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < t.column_names.size(); ++i)
      if (text::iequals(text::trim(t.column_names[i]), text::trim(name))) return i;
    return std::nullopt;
  };
  if (const auto* index = std::get_if<std::size_t>(&ref)) {
    if (*index < t.columns.size()) return *index;
    return fail(Errc::not_found, fmt::format("{}:{}: no {} column {} (0-based): the file has {} columns", what, line,
                                             axis, *index, t.columns.size()));
  }
  if (const auto* name = std::get_if<std::string>(&ref)) {
    if (const auto i = find(*name)) return *i;
    return fail(Errc::not_found, fmt::format("{}:{}: no {} column named '{}' ({})", what, line, axis,
                                             text::excerpt(*name), column_list(t)));
  }
  for (const auto name : defaults)
    if (const auto i = find(name)) return *i;
  return fallback;
}

Result<void> check_monotonic(const Spectrum& s, const std::vector<std::size_t>& lines, std::string_view what) {
  const bool ascending = s.x[1] > s.x[0];
  for (std::size_t i = 1; i < s.x.size(); ++i) {
    if (ascending ? s.x[i] > s.x[i - 1] : s.x[i] < s.x[i - 1]) continue;
    if (s.x[i] == s.x[i - 1])
      return fail(Errc::parse_error, fmt::format("{}:{}: x repeats the value {} of line {}; x must be strictly "
                                                 "monotonic",
                                                 what, lines[i], format_double(s.x[i]), lines[i - 1]));
    return fail(Errc::parse_error, fmt::format("{}:{}: x is not strictly {}: {} after {} on line {}", what, lines[i],
                                               ascending ? "increasing" : "decreasing", format_double(s.x[i]),
                                               format_double(s.x[i - 1]), lines[i - 1]));
  }
  return {};
}

}  // namespace

Result<Spectrum> parse_text(std::string_view text_in, std::string_view what, const TextReadOptions& options) {
  auto parsed = text::parse_table(text_in, what);
  if (!parsed) return tl::unexpected(parsed.error());
  const TableParse& p = *parsed;
  const TextTable& t = p.table;
  auto xc = resolve_column(p, options.x_column, text::default_x_names(p.flavour), 0, what, "x");
  if (!xc) return tl::unexpected(xc.error());
  // The y column defaults to the second one, or the first when x was put there.
  auto yc = resolve_column(p, options.y_column, text::default_y_names(p.flavour), *xc == 1 ? 0 : 1, what, "y");
  if (!yc) return tl::unexpected(yc.error());
  const std::string& x_name = t.column_names[*xc];
  if (p.flavour == text::Flavour::bwtek && !options.x_unit && text::iequals(x_name, "Wavenumber"))
    return fail(Errc::unsupported,
                fmt::format("{}:{}: the BWTek 'Wavenumber' column is absolute (1e7/wavelength), not a Raman shift; "
                            "choose 'Raman Shift' or 'Wavelength', or give the x unit",
                            what, p.names_line));

  Spectrum s;
  std::vector<std::size_t> lines;
  const auto& xs = t.columns[*xc];
  const auto& ys = t.columns[*yc];
  s.x.reserve(xs.size());
  s.y.reserve(ys.size());
  lines.reserve(xs.size());
  for (std::size_t r = 0; r < xs.size(); ++r) {
    // NaN only marks a blank cell of a flavour that leaves cells blank: such rows are not
    // points (BWTek's uncalibrated pixels).
    if (std::isnan(xs[r]) || std::isnan(ys[r])) continue;
    s.x.push_back(xs[r]);
    s.y.push_back(ys[r]);
    lines.push_back(t.row_lines[r]);
  }
  if (s.size() < 2)
    return fail(Errc::parse_error,
                fmt::format("{}:{}: fewer than two rows have both {} and {}", what, t.row_lines.front(),
                            text::column_label(t, *xc), text::column_label(t, *yc)));
  if (auto r = check_monotonic(s, lines, what); !r) return tl::unexpected(r.error());

  s.x_unit = text::unit_from_column_name(x_name).value_or(XUnit::raman_shift_cm1);
  const std::string& y_name = t.column_names[*yc];
  s.y_label = y_name.empty() ? "counts" : std::string(text::trim(y_name));
  if (auto r = text::apply_header_metadata(p, what, s); !r) return tl::unexpected(r.error());
  if (options.x_unit) s.x_unit = *options.x_unit;
  if (auto r = validate(s, what); !r) return tl::unexpected(r.error());
  return s;
}

Result<Spectrum> read_text(const std::filesystem::path& path, const TextReadOptions& options) {
  auto content = read_file(path);
  if (!content) return tl::unexpected(content.error());
  return parse_text(*content, path.string(), options);
}

}  // namespace ramanbench::spectra
