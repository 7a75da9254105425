// Low-level syntax of delimited text spectra: line splitting, cell tokenizing and number
// parsing. Private to the text reader; everything here works on string_views into the
// caller's buffer so that a 10k-row file is read without a copy per cell.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/text.hpp"

namespace ramanbench::spectra::text {

using base::Line;

// base::split_lines after dropping a UTF-8 byte-order mark.
std::vector<Line> split_lines(std::string_view text);

// Blanks are space, tab, CR, LF, VT and FF: a superset of what apply_field trims, so that
// values this reader hands on survive a write/read cycle unchanged.
inline std::string_view trim(std::string_view s) { return base::trim(s, base::k_white_space); }
std::string lower(std::string_view s);
bool iequals(std::string_view a, std::string_view b);
bool istarts_with(std::string_view s, std::string_view prefix);

enum class Delimiter { comma, semicolon, tab, whitespace };

struct Syntax {
  Delimiter delimiter = Delimiter::whitespace;
  // A cell with exactly one ',' and no '.' is a decimal comma. Only turned on where a comma
  // cannot be the separator: ';'- or tab-separated files, or whitespace-separated files
  // whose first data row only makes sense with decimal commas.
  bool decimal_comma = false;
};

// Splits a line into trimmed cells. A quoted cell ("a, b") loses its quotes and may contain
// the delimiter; one empty cell after a trailing separator is dropped.
void split_cells(std::string_view line, Delimiter d, std::vector<std::string_view>& cells);

enum class CellKind { number, blank, text, non_finite };

// A whole cell as a number: optional '+', std::from_chars syntax. NaN, infinities and
// values beyond the range of a double are non_finite, so that the caller can reject them
// by name rather than read them as text.
CellKind parse_cell(std::string_view cell, bool decimal_comma, double& value);

// True when a trimmed line starts with a number, or with a spelled NaN/infinity, so that
// such a row is read (and rejected) as data instead of being taken for a header line.
bool starts_with_number(std::string_view line);

// Chooses the delimiter and decimal mark from the first data row.
Syntax detect_syntax(std::string_view first_row);

// A number followed by an optional unit: "490.20 nm", "300 sec", "-69.0 C", "2500".
struct Quantity {
  double value = 0;
  std::string unit;  // lower-case, trimmed; empty when none
};
std::optional<Quantity> parse_quantity(std::string_view text, bool decimal_comma);

// Parses a whole trimmed string as a non-negative integer.
std::optional<long long> parse_count(std::string_view text);

}  // namespace ramanbench::spectra::text
