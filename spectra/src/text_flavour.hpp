// The dialects ("flavours") of delimited-text spectra the reader knows: how each is
// recognised, how its header lines split into key/value pairs, which columns it means by
// default, and the counts it declares that the data must match.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "text_syntax.hpp"

namespace ramanbench::spectra::text {

enum class Flavour {
  generic,     // any CSV/TSV/whitespace table; named "csv", "tsv" or "whitespace"
  ramanbench,  // our own CSV: "# RamanBench spectrum", "# key: value" lines, named columns
  rruff,       // rruff.info: "##KEY=value" lines, "x, y" rows, "##END="
  enlighten,   // Wasatch ENLIGHTEN: "key,value" rows, a blank line, Pixel,Wavenumber,...
  horiba,      // Horiba LabSpec: "#Key=<TAB>value" lines, tab-separated rows
  bwtek,       // B&W Tek BWSpec: "key;value" lines, decimal commas, blank calibrated cells
  jasco,       // JASCO Spectra Manager: "KEY<TAB>value" lines, XYDATA, rows, extended trailer
};

std::string flavour_name(Flavour f, Delimiter d);

// Recognises the flavour from the lines before the first data row. JCAMP-DX text is refused
// here (Errc::unsupported) rather than misread as a table of its compressed lines.
Result<Flavour> detect_flavour(std::span<const Line> lines, std::string_view what);

// Comment lines start with '#', '%', '//' or ';' (the last not inside a ';'-separated data
// block, where it would be a row with an empty first cell).
bool is_comment(std::string_view trimmed, bool semicolon_rows);
// The text after the comment marker; for our own CSV exactly one '#' is removed so that a
// key that itself starts with '#' survives.
std::string_view comment_body(std::string_view trimmed, Flavour f);

enum class CommentField { field, not_a_field, malformed };
CommentField split_comment_field(Flavour f, std::string_view body, Field& out);

// Splits an uncommented header line ("Model,WP-785", "coefs_a0;530,77", "NPOINTS\t3988")
// at the first delimiter of the data block, else at ':' or '='.
Field split_header_line(std::string_view line, Delimiter d);

// Column names the flavour means when the caller names none, most wanted first.
std::span<const std::string_view> default_x_names(Flavour f);
std::span<const std::string_view> default_y_names(Flavour f);

// BWTek leaves Wavelength/Wavenumber/Raman Shift blank for pixels outside its calibration.
bool allows_blank_cells(Flavour f);

// Trailer lines after the data block: RRUFF's "##END=" closes the file, JASCO's
// "##### Extended Information" opens a key<TAB>value section.
bool is_end_marker(Flavour f, std::string_view comment_body);
bool opens_trailer(Flavour f, std::string_view trimmed_line);
bool requires_end_marker(Flavour f);

// The header key holding the number of data rows the file declares ("NPOINTS", "pixel_num",
// our "points"), or empty when the flavour declares none.
std::string_view declared_rows_key(Flavour f);

}  // namespace ramanbench::spectra::text
