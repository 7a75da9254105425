// Reads an HDF5 series back (layout in series_writer.hpp); errors name the file and dataset.
#include <fmt/core.h>

#include <algorithm>
#include <array>

#include "hdf5_support.hpp"
#include "ramanbench/core/series/series_writer.hpp"

namespace ramanbench::core::series {

using h5::dims_of;
using h5::read_double_attr;
using h5::read_string_attr;

namespace {

// The first `rows` rows of /NAME, which must have `cols` columns and `rows` rows (at least
// `rows` when not `exact`).
template <class T>
Result<void> read_prefix(hid_t file, const std::filesystem::path& path, const char* name, hid_t mem_type, hsize_t rows,
                         hsize_t cols, std::vector<T>& out, bool exact = true) {
  h5::Id ds(H5Dopen2(file, name, H5P_DEFAULT));
  if (!ds.valid()) return tl::unexpected(h5::error(path, fmt::format("no dataset /{}", name), Errc::parse_error));
  const auto d = dims_of(ds.get());
  if (!d || (*d)[0] < rows || (exact && (*d)[0] != rows) || (*d)[1] != cols)
    return fail(Errc::parse_error, fmt::format("{}: /{} has the wrong shape (expected {}{} x {})", path.string(), name,
                                               exact ? "" : "at least ", rows, cols));
  out.resize(static_cast<std::size_t>(rows * cols));
  if (!h5::read_rows(ds.get(), mem_type, rows, cols, out.data()))
    return tl::unexpected(h5::error(path, fmt::format("cannot read /{}", name)));
  return {};
}

// Rows of /NAME (0 when it is missing or not a simple dataset).
hsize_t rows_of(hid_t file, const char* name) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return 0;
  h5::Id ds(H5Dopen2(file, name, H5P_DEFAULT));
  const auto d = ds.valid() ? dims_of(ds.get()) : std::nullopt;
  return d ? (*d)[0] : 0;
}

}  // namespace

// A file whose writer was killed may hold datasets of different lengths and, past the last
// complete frame, rows never written: what is read is the complete frames, a contiguous
// prefix (`cut_last_line` tells that rows were left out).
Result<SeriesContents> read_hdf5_series(const std::filesystem::path& path) {
  h5::LibraryLock lock;
  bool unclosed = false;
  h5::Id file = h5::open_for_reading(path, &unclosed);
  if (!file.valid()) return tl::unexpected(h5::error(path, "cannot open the series file", Errc::io_error));
  const hid_t f = file.get();
  SeriesContents c;
  c.meta.instrument = read_string_attr(f, "instrument").value_or("");
  c.meta.serial = read_string_attr(f, "serial").value_or("");
  c.meta.start_time_utc = read_string_attr(f, "start_time_utc").value_or("");
  c.meta.software_version = read_string_attr(f, "software_version").value_or("");
  c.meta.integration_ms = read_double_attr(f, "integration_ms").value_or(0);
  c.meta.excitation_nm = read_double_attr(f, "excitation_nm");
  c.meta.power_mw = read_double_attr(f, "power_mw");
  if (read_string_attr(f, "format").value_or("") != "ramanbench-series-1")
    return fail(Errc::parse_error, fmt::format("{}: not a RamanBench series (root attribute format)", path.string()));

  h5::Id x(H5Dopen2(f, "x", H5P_DEFAULT));
  if (!x.valid()) return tl::unexpected(h5::error(path, "no dataset /x", Errc::parse_error));
  const auto xd = dims_of(x.get());
  if (!xd) return fail(Errc::parse_error, fmt::format("{}: /x is not a vector", path.string()));
  const hsize_t pixels = (*xd)[0];
  c.meta.x_unit = read_string_attr(x.get(), "unit").value_or("");
  x.reset();
  if (auto r = read_prefix(f, path, "x", H5T_NATIVE_DOUBLE, pixels, 1, c.meta.x); !r) return tl::unexpected(r.error());

  c.meta.store_raw = H5Lexists(f, "raw", H5P_DEFAULT) > 0;
  const hsize_t frames = rows_of(f, "sequence");
  hsize_t rows = std::min({frames, rows_of(f, "timestamps_s"), rows_of(f, "spectra")});
  if (c.meta.store_raw) rows = std::min(rows, rows_of(f, "raw"));
  if (!unclosed) rows = frames;  // a closed file must be whole: a short dataset is an error below
  const bool exact = !unclosed;
  if (auto r = read_prefix(f, path, "sequence", H5T_NATIVE_UINT64, rows, 1, c.seq, exact); !r)
    return tl::unexpected(r.error());
  if (auto r = read_prefix(f, path, "timestamps_s", H5T_NATIVE_DOUBLE, rows, 1, c.t_s, exact); !r)
    return tl::unexpected(r.error());
  if (unclosed) rows = h5::complete_rows(c.seq, c.t_s);
  c.seq.resize(static_cast<std::size_t>(rows));
  c.t_s.resize(static_cast<std::size_t>(rows));
  c.cut_last_line = rows < frames;
  if (auto r = read_prefix(f, path, "spectra", H5T_NATIVE_DOUBLE, rows, pixels, c.counts, exact); !r)
    return tl::unexpected(r.error());
  if (c.meta.store_raw)
    if (auto r = read_prefix(f, path, "raw", H5T_NATIVE_UINT16, rows, pixels, c.raw, exact); !r)
      return tl::unexpected(r.error());
  return c;
}

}  // namespace ramanbench::core::series
