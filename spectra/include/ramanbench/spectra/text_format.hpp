// Delimited text spectra: CSV/TSV/whitespace files with two or more columns, and the
// instrument exports found in the field (RRUFF, ENLIGHTEN, Horiba, BWTek, JASCO/rampy).
// The writer emits a `# key: value` metadata header and named columns.
//
// Reading. One pass over the lines: header lines (comments starting with '#', '%', ';' or
// '//', key/value rows, one row of column names) until the first line that starts with a
// number; from there every line that is not blank or a comment must be a complete row of
// finite numbers with the same number of cells as the first, until a trailer the flavour
// recognises (RRUFF "##END=", JASCO "##### Extended Information"). Separators are ',', ';',
// tab or runs of blanks, chosen from the first data row; decimal commas are read only where
// they cannot be separators (';'- or tab-separated files, or blank-separated rows like
// "1,5 2,5"). UTF-8 BOM, LF/CRLF/CR line ends, quoted cells and a trailing separator are
// accepted. Every malformed input is an Errc::parse_error "FILE:LINE: what"; a column the
// caller asks for that the file lacks is Errc::not_found naming the column.
//
// Writing (format_csv): `# RamanBench spectrum`, `# points: N`, then one `# key: value` line
// per metadata_to_fields() entry, then the column row `<x>,intensity` where <x> is
// `raman_shift_cm1`, `wavelength_nm` or `pixel` by x unit, then `x,y` rows in shortest
// round-trip form. Keys or values a plain line cannot carry (line breaks, control
// characters, ':' in a key, blanks at either end, a leading '"') are written as JSON-quoted
// strings. Reading such a file back gives the same Spectrum, bit for bit; peaks are not
// stored in the CSV (the JCAMP-DX and JSON writers keep them). pandas reads it with
// `pd.read_csv(path, comment="#")`.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::spectra {

// A column chosen by header name (case-insensitive) or by 0-based index.
using ColumnRef = std::variant<std::monostate, std::size_t, std::string>;

struct TextReadOptions {
  ColumnRef x_column;           // default: the flavour's x column, else the first column
  ColumnRef y_column;           // default: the flavour's y column, else the second column
  std::optional<XUnit> x_unit;  // overrides what the header says (or the default cm-1)
};

// Every numeric column of a text file, with the metadata found in its header.
struct TextTable {
  // "ramanbench", "rruff", "enlighten", "horiba", "bwtek", "jasco", or for any other table
  // "csv" (',' or ';'), "tsv" (tab) or "whitespace".
  std::string flavour;
  std::vector<std::string> column_names;  // empty strings where the file names none
  // columns[c][row]. All values are finite, except that a quiet NaN marks a blank cell in
  // the flavours whose exports leave cells blank (BWTek, for pixels outside its wavelength
  // calibration); everywhere else a blank cell is a parse error.
  std::vector<std::vector<double>> columns;
  std::vector<Field> header_fields;    // key/value pairs from the header (and trailer), in file order
  std::vector<std::size_t> row_lines;  // 1-based line number of each row
};

// `what` names the source in error messages ("file.txt:LINE: ...").
Result<TextTable> parse_text_table(std::string_view text, std::string_view what);

// The spectrum of the chosen x and y columns. Rows where either is blank are dropped (BWTek,
// as its own software does); x must be strictly monotonic (ascending or descending, the
// file's order is kept). Header fields that mean a Metadata field set it; the others go to
// meta.extra under their own key; a pixel->nm polynomial becomes meta.wavelength_coeffs only
// where it describes the file's rows (BWTek; ENLIGHTEN when "Pixel Count" equals the rows,
// not its resampled library spectra). The x unit comes from options, else the header, else
// the x column's name (Raman shift/wavenumber -> cm-1, wavelength -> nm, pixel -> pixel),
// else cm-1.
Result<Spectrum> parse_text(std::string_view text, std::string_view what, const TextReadOptions& options = {});
Result<Spectrum> read_text(const std::filesystem::path& path, const TextReadOptions& options = {});

// CSV with a `# key: value` header (metadata_to_fields) and columns `x,y` named by unit.
// format_csv expects a spectrum that passes validate(); write_csv checks it and writes
// atomically (write_file_atomic).
std::string format_csv(const Spectrum& s);
Result<void> write_csv(const std::filesystem::path& path, const Spectrum& s);

// The name of the x column format_csv writes for `unit`.
std::string_view csv_x_column_name(XUnit unit);

}  // namespace ramanbench::spectra
