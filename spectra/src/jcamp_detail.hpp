// Internal pieces of the JCAMP-DX reader and writer, shared by the jcamp_*.cpp files: the
// labelled-data-record (LDR) splitter, the ASDF codec, number formatting and the metadata
// label scheme. Nothing here is public API.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::spectra::jcamp {

// ---- LDRs and blocks (jcamp_ldr.cpp) ----

// One physical line: `$$` comment, trailing blanks and the line break removed. The view
// points into the text given to split_blocks().
struct TextLine {
  std::size_t number = 0;  // 1-based
  std::string_view text;
};

// `##LABEL=value`; the value runs on over the following lines until the next `##`.
struct Ldr {
  std::string label;                        // as written, blanks around it trimmed
  std::string key;                          // normalised: upper case, blanks, '-', '/' and '_' removed
  std::size_t line = 0;                     // line of the `##`
  std::vector<TextLine> lines;              // lines[0]: text after '=' (leading blanks trimmed), then the rest
  [[nodiscard]] std::string value() const;  // all lines joined with '\n', trimmed
};

struct Block {
  std::size_t title_line = 0;
  std::size_t end_line = 0;
  std::size_t nested_blocks = 0;  // blocks opened directly inside this one (checked against ##BLOCKS)
  std::vector<Ldr> ldrs;          // in file order, ##TITLE first, ##END not included
};

// The label-matching rule of JCAMP-DX: case-insensitive, blanks, '-', '/' and '_' ignored.
std::string normalise_label(std::string_view label);

// Every block of the file (nested LINK children included), in the order their ##TITLE
// appears. Errors: text outside blocks, ##END without a block, a block without ##END.
Result<std::vector<Block>> split_blocks(std::string_view text, std::string_view what);

// ---- numbers (jcamp_numbers.cpp) ----

// Shortest round-trip digits in positional notation ("100000", "0.0000001", "-0"), which every
// JCAMP-DX reader accepts; scientific "1.5E-300" only where positional would be very long.
std::string format_affn(double v);

// x_i = first_x + i*delta_x, computed the same way by the writer (to decide whether XYDATA
// reproduces x exactly) and the reader.
double x_at(double first_x, double delta_x, std::size_t i);

// ---- ASDF (jcamp_asdf.cpp) ----

// Where an (X++(Y..Y)) line starts: its X value and the index of the first ordinate it
// describes (a DIF Y checkpoint describes the previous line's last point).
struct XLineStart {
  std::size_t line = 0;
  double x_file = 0;        // the X as written (before XFACTOR)
  double x_resolution = 0;  // one unit in the last written digit of that X
  std::size_t first_index = 0;
};

struct XppData {
  std::vector<double> y_file;  // ordinates as written (before YFACTOR), checkpoints removed
  std::vector<XLineStart> line_starts;
};

// Decodes the data lines of ##XYDATA=(X++(Y..Y)) in AFFN, PAC, SQZ, DIF and DUP forms (mixed
// freely), checking every DIF Y checkpoint. More than max_points ordinates is an error.
Result<XppData> decode_xppyy(std::span<const TextLine> lines, std::string_view what, std::size_t max_points);

struct AffnTable {
  std::vector<double> values;
  std::vector<std::size_t> lines;  // line of each value
};

// The AFFN numbers of an (XY..XY) or (XYW..XYW) table; blanks, tabs, commas and semicolons all
// separate values (writers disagree on which they use).
Result<AffnTable> decode_affn_table(std::span<const TextLine> lines, std::string_view what, std::size_t max_values);

// ---- metadata labels (jcamp_metadata.cpp) ----

// The private label that carries metadata_to_fields() exactly: `##$RAMANBENCH <key>=<value>`.
inline constexpr std::string_view k_private_prefix = "$RAMANBENCH";

// Appends one private label per metadata field (see jcamp_format.hpp for the scheme).
void append_private_fields(std::string& out, const Spectrum& s);

// The field carried by a `##$RAMANBENCH ...` LDR; nullopt when the LDR is not one of ours.
Result<std::optional<Field>> decode_private_field(const Ldr& ldr, std::string_view what);

// Printable single-line ASCII for a standard label's value (which only informs other
// programs; the exact value travels in a private field): other bytes become '?', `$$`
// cannot start a comment, at most max_chars.
std::string sanitize_value(std::string_view text, std::size_t max_chars);

// Appends the standard labels describing the metadata (##ORIGIN, ##LONGDATE, ...).
void append_standard_metadata(std::string& out, const Spectrum& s);

// For files from other programs: sets title, sample, instrument model and processing from the
// standard labels, everything else lands in meta.extra as "jcamp.<LABEL>".
void apply_foreign_label(Spectrum& s, const Ldr& ldr);

}  // namespace ramanbench::spectra::jcamp
