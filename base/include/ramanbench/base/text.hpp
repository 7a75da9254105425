// Text helpers every file reader shares: trimming, line splitting with 1-based line numbers
// (so errors can name the line), field splitting and strict number parsing.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace ramanbench::base {

// Space and tab: what separates fields on a line.
inline constexpr std::string_view k_blanks = " \t";
// Blanks and a stray CR (a CRLF file split at LF).
inline constexpr std::string_view k_blanks_cr = " \t\r";
// Every ASCII white-space character: space, tab, CR, LF, VT, FF.
inline constexpr std::string_view k_white_space = " \t\r\n\v\f";

// `s` without leading and trailing characters of `chars`.
std::string_view trim(std::string_view s, std::string_view chars = k_blanks_cr);

struct Line {
  std::string_view text;   // without its line end
  std::size_t number = 0;  // 1-based, as editors count
};

// Splits at LF, CRLF and a lone CR (old Mac exports). A final line end ends the last line
// and starts none; an empty text has no lines.
std::vector<Line> split_lines(std::string_view text);

// The fields of `line` between `separator`s, each trimmed of blanks and CR (an empty line
// gives one empty field).
std::vector<std::string_view> split_on(std::string_view line, char separator);

// The runs of non-blank characters of `line`.
std::vector<std::string_view> split_blanks(std::string_view line);

// A finite double spelled exactly by `s` (blanks around it and a leading '+' allowed), or
// nothing: also for "nan", "inf", an overflow and trailing characters.
std::optional<double> parse_finite(std::string_view s);

}  // namespace ramanbench::base
