// Line splitting, cell tokenizing and number parsing for the delimited-text reader.
#include "text_syntax.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

namespace ramanbench::spectra::text {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

char to_lower_ascii(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool is_nonfinite_word(std::string_view token) {
  if (!token.empty() && (token.front() == '+' || token.front() == '-')) token.remove_prefix(1);
  return iequals(token, "nan") || iequals(token, "inf") || iequals(token, "infinity");
}

// The cell between its quotes; a doubled quote inside stays doubled (numeric files never
// need it, and names keep enough of their text to be recognised).
std::size_t scan_quoted(std::string_view line, std::size_t open) {
  std::size_t i = open + 1;
  while (i < line.size()) {
    if (line[i] == '"') {
      if (i + 1 < line.size() && line[i + 1] == '"') {
        i += 2;
        continue;
      }
      return i;
    }
    ++i;
  }
  return std::string_view::npos;
}

std::string_view unquote(std::string_view cell) {
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') return cell.substr(1, cell.size() - 2);
  return cell;
}

}  // namespace

std::vector<Line> split_lines(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return base::split_lines(text);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = to_lower_ascii(c);
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (to_lower_ascii(a[i]) != to_lower_ascii(b[i])) return false;
  return true;
}

bool istarts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && iequals(s.substr(0, prefix.size()), prefix);
}

void split_cells(std::string_view line, Delimiter d, std::vector<std::string_view>& cells) {
  cells.clear();
  if (d == Delimiter::whitespace) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i >= line.size()) break;
      std::size_t end = i;
      if (line[i] == '"') {
        const std::size_t close = scan_quoted(line, i);
        end = close == std::string_view::npos ? line.size() : close + 1;
      }
      while (end < line.size() && !is_blank(line[end])) ++end;
      cells.push_back(unquote(line.substr(i, end - i)));
      i = end;
    }
    return;
  }
  const char sep = d == Delimiter::comma ? ',' : d == Delimiter::semicolon ? ';' : '\t';
  std::size_t i = 0;
  while (true) {
    std::size_t end = i;
    while (end < line.size() && (line[end] == ' ' || line[end] == '\t') && line[end] != sep) ++end;
    if (end < line.size() && line[end] == '"') {
      const std::size_t close = scan_quoted(line, end);
      if (close != std::string_view::npos) end = close;
    }
    while (end < line.size() && line[end] != sep) ++end;
    cells.push_back(unquote(trim(line.substr(i, end - i))));
    if (end >= line.size()) break;
    i = end + 1;
  }
  if (cells.size() > 1 && cells.back().empty()) cells.pop_back();
}

CellKind parse_cell(std::string_view cell, bool decimal_comma, double& value) {
  cell = trim(cell);
  if (cell.empty()) return CellKind::blank;
  std::string_view body = cell;
  if (body.front() == '+') {
    body.remove_prefix(1);
    if (body.empty() || body.front() == '+' || body.front() == '-') return CellKind::text;
  }
  std::array<char, 64> buf{};
  const std::size_t comma = body.find(',');
  if (comma != std::string_view::npos) {
    // Only a single decimal comma in a number that has no decimal point: "1,234.5" is
    // neither a European nor an English number we can read without guessing.
    if (!decimal_comma || body.find(',', comma + 1) != std::string_view::npos ||
        body.find('.') != std::string_view::npos || body.size() >= buf.size())
      return CellKind::text;
    std::memcpy(buf.data(), body.data(), body.size());
    buf[comma] = '.';
    body = std::string_view(buf.data(), body.size());
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec == std::errc::result_out_of_range) return CellKind::non_finite;
  if (ec != std::errc() || ptr != body.data() + body.size()) return CellKind::text;
  if (!std::isfinite(v)) return CellKind::non_finite;
  value = v;
  return CellKind::number;
}

bool starts_with_number(std::string_view line) {
  if (!line.empty() && line.front() == '"') line.remove_prefix(1);
  std::size_t i = 0;
  if (i < line.size() && (line[i] == '+' || line[i] == '-')) ++i;
  if (i < line.size() && is_digit(line[i])) return true;
  if (i + 1 < line.size() && (line[i] == '.' || line[i] == ',') && is_digit(line[i + 1])) return true;
  const std::size_t end = line.find_first_of(",;\t \"");
  return is_nonfinite_word(line.substr(0, end));
}

Syntax detect_syntax(std::string_view row) {
  // The first candidate under which the row is two or more numbers (blank cells allowed:
  // BWTek rows have them) wins; "1,5 2,5" fails as a comma row ("5 2") and reads as a
  // blank-separated row with decimal commas.
  struct Candidate {
    Syntax syntax;
    char needs;  // the row must contain it for the candidate to be tried
  };
  static constexpr std::array<Candidate, 5> kCandidates = {{{{Delimiter::tab, true}, '\t'},
                                                            {{Delimiter::semicolon, true}, ';'},
                                                            {{Delimiter::comma, false}, ','},
                                                            {{Delimiter::whitespace, true}, ','},
                                                            {{Delimiter::whitespace, false}, ' '}}};
  std::vector<std::string_view> cells;
  for (const Candidate& c : kCandidates) {
    if (c.needs != ' ' && row.find(c.needs) == std::string_view::npos) continue;
    split_cells(row, c.syntax.delimiter, cells);
    std::size_t numbers = 0;
    bool all = true;
    for (auto cell : cells) {
      double v = 0;
      const CellKind k = parse_cell(cell, c.syntax.decimal_comma, v);
      numbers += k == CellKind::number ? 1 : 0;
      all = all && (k == CellKind::number || k == CellKind::blank);
    }
    if (all && numbers >= 2) return c.syntax;
  }
  // Nothing reads cleanly: keep the most likely separator so that the row's own errors are
  // reported cell by cell.
  for (const Candidate& c : kCandidates)
    if (c.needs != ' ' && row.find(c.needs) != std::string_view::npos) return c.syntax;
  return {Delimiter::whitespace, false};
}

std::optional<Quantity> parse_quantity(std::string_view text, bool decimal_comma) {
  text = trim(text);
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  while (i < text.size() && (is_digit(text[i]) || text[i] == '.' || (decimal_comma && text[i] == ','))) ++i;
  if (i + 1 < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
    if (j < text.size() && is_digit(text[j])) {
      while (j < text.size() && is_digit(text[j])) ++j;
      i = j;
    }
  }
  Quantity q;
  if (parse_cell(text.substr(0, i), decimal_comma, q.value) != CellKind::number) return std::nullopt;
  q.unit = lower(trim(text.substr(i)));
  return q;
}

std::optional<long long> parse_count(std::string_view text) {
  text = trim(text);
  long long n = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || n < 0) return std::nullopt;
  return n;
}

}  // namespace ramanbench::spectra::text
