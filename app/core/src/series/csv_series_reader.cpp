// Reads a by-row CSV series back: header fields, the x axis from the column row, then every
// complete row. A last line without its newline (cut by a crash) is ignored and reported.
#include <fmt/core.h>

#include <charconv>

#include "csv_series_format.hpp"
#include "ramanbench/core/series/series_writer.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::core::series {

namespace {

bool parse_number(std::string_view s, double& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

bool parse_number(std::string_view s, std::uint64_t& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

// Splits at ',' without copying.
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

}  // namespace

Result<SeriesContents> read_csv_series(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::string name = path.string();
  SeriesContents c;
  std::string_view rest(*text);
  std::size_t line_no = 0;
  bool have_columns = false;
  std::size_t pixels = 0;
  std::vector<std::string_view> cells;
  const auto bad = [&](std::string_view what) {
    return fail(Errc::parse_error, fmt::format("{}:{}: {}", name, line_no, what));
  };
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    if (nl == std::string_view::npos) {  // a row cut by a crash
      c.cut_last_line = true;
      break;
    }
    std::string_view line = rest.substr(0, nl);
    rest.remove_prefix(nl + 1);
    ++line_no;
    if (line_no == 1) {
      if (line != csv::k_magic) return bad("not a RamanBench series (first line)");
      continue;
    }
    if (!have_columns) {
      if (line.starts_with("# ")) {
        const std::size_t colon = line.find(": ", 2);
        if (colon == std::string_view::npos) return bad("header line without 'key: value'");
        const std::string_view key = line.substr(2, colon - 2);
        const std::string value(line.substr(colon + 2));
        double v = 0;
        const auto num = [&](std::optional<double>& dst) -> Result<void> {
          if (!parse_number(value, v)) return bad(fmt::format("{}: not a number '{}'", key, value));
          dst = v;
          return {};
        };
        Result<void> r;
        if (key == "instrument")
          c.meta.instrument = value;
        else if (key == "serial")
          c.meta.serial = value;
        else if (key == "start_time_utc")
          c.meta.start_time_utc = value;
        else if (key == "software_version")
          c.meta.software_version = value;
        else if (key == "x_unit")
          c.meta.x_unit = value;
        else if (key == "excitation_nm")
          r = num(c.meta.excitation_nm);
        else if (key == "power_mw")
          r = num(c.meta.power_mw);
        else if (key == "integration_ms") {
          std::optional<double> t;
          r = num(t);
          if (r) c.meta.integration_ms = *t;
        } else if (key == "pixels") {
          std::uint64_t n = 0;
          if (!parse_number(value, n)) return bad("pixels: not a count");
          pixels = n;
        } else if (key == "format") {
          if (value != csv::k_format) return bad(fmt::format("format: unknown '{}'", value));
        }
        if (!r) return tl::unexpected(r.error());
        continue;
      }
      split(line, cells);
      if (cells.size() < 3 || cells[0] != "seq" || cells[1] != "t_s")
        return bad("expected the column row 'seq,t_s,x...'");
      c.meta.x.resize(cells.size() - 2);
      for (std::size_t i = 2; i < cells.size(); ++i)
        if (!parse_number(cells[i], c.meta.x[i - 2]))
          return bad(fmt::format("column {}: x value '{}' is not a number", i + 1, cells[i]));
      if (pixels != 0 && pixels != c.meta.x.size())
        return bad(fmt::format("{} x columns, the header says {} pixels", c.meta.x.size(), pixels));
      pixels = c.meta.x.size();
      c.meta.store_raw = false;
      have_columns = true;
      continue;
    }
    split(line, cells);
    if (cells.size() != pixels + 2) return bad(fmt::format("{} cells, expected {}", cells.size(), pixels + 2));
    std::uint64_t seq = 0;
    double t = 0;
    if (!parse_number(cells[0], seq)) return bad(fmt::format("seq '{}' is not a count", cells[0]));
    if (!parse_number(cells[1], t)) return bad(fmt::format("t_s '{}' is not a number", cells[1]));
    c.seq.push_back(seq);
    c.t_s.push_back(t);
    const std::size_t base = c.counts.size();
    c.counts.resize(base + pixels);
    for (std::size_t i = 0; i < pixels; ++i)
      if (!parse_number(cells[i + 2], c.counts[base + i]))
        return bad(fmt::format("column {}: '{}' is not a number", i + 3, cells[i + 2]));
  }
  if (!have_columns) return fail(Errc::parse_error, fmt::format("{}: no column row 'seq,t_s,x...'", name));
  return c;
}

}  // namespace ramanbench::core::series
