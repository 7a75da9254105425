// format_csv / write_csv: RamanBench's own CSV, readable by spreadsheets and by
// pandas.read_csv(comment="#"), and read back by parse_text bit for bit.
#include <fmt/format.h>

#include "csv_header.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"

namespace ramanbench::spectra {

std::string_view csv_x_column_name(XUnit unit) {
  switch (unit) {
    case XUnit::pixel: return "pixel";
    case XUnit::wavelength_nm: return "wavelength_nm";
    case XUnit::raman_shift_cm1: return "raman_shift_cm1";
  }
  return "pixel";
}

std::string format_csv(const Spectrum& s) {
  std::string out;
  out.reserve(512 + s.size() * 24);
  out += csv::kMagicLine;
  out += '\n';
  // The row count lets the reader tell a complete file from one cut at a line end.
  out += csv::header_line(csv::kPointsKey, std::to_string(s.size()));
  out += '\n';
  for (const auto& [key, value] : metadata_to_fields(s)) {
    out += csv::header_line(key, value);
    out += '\n';
  }
  out += csv_x_column_name(s.x_unit);
  out += ",intensity\n";
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    out += format_double(s.x[i]);
    out += ',';
    out += format_double(s.y[i]);
    out += '\n';
  }
  return out;
}

Result<void> write_csv(const std::filesystem::path& path, const Spectrum& s) {
  if (auto v = validate(s, path.string()); !v) return v;
  return write_file_atomic(path, format_csv(s));
}

}  // namespace ramanbench::spectra
