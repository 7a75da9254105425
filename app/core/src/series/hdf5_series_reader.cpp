// Reads an HDF5 series back (layout in series_writer.hpp); errors name the file and dataset.
#include <fmt/core.h>

#include <array>

#include "hdf5_support.hpp"
#include "ramanbench/core/series/series_writer.hpp"

namespace ramanbench::core::series {

using h5::dims_of;
using h5::read_double_attr;
using h5::read_string_attr;

namespace {

template <class T>
Result<void> read_all(hid_t file, const std::filesystem::path& path, const char* name, hid_t mem_type, hsize_t rows,
                      hsize_t cols, std::vector<T>& out) {
  h5::Id ds(H5Dopen2(file, name, H5P_DEFAULT));
  if (!ds.valid()) return tl::unexpected(h5::error(path, fmt::format("no dataset /{}", name), Errc::parse_error));
  const auto d = dims_of(ds.get());
  if (!d || (*d)[0] != rows || (*d)[1] != cols)
    return fail(Errc::parse_error, fmt::format("{}: /{} has the wrong shape (expected {} x {})", path.string(), name, rows, cols));
  out.resize(static_cast<std::size_t>(rows * cols));
  if (rows > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    return tl::unexpected(h5::error(path, fmt::format("cannot read /{}", name)));
  return {};
}

}  // namespace

Result<SeriesContents> read_hdf5_series(const std::filesystem::path& path) {
  h5::LibraryLock lock;
  h5::Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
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
  if (auto r = read_all(f, path, "x", H5T_NATIVE_DOUBLE, pixels, 1, c.meta.x); !r) return tl::unexpected(r.error());

  h5::Id seq(H5Dopen2(f, "sequence", H5P_DEFAULT));
  if (!seq.valid()) return tl::unexpected(h5::error(path, "no dataset /sequence", Errc::parse_error));
  const auto sd = dims_of(seq.get());
  if (!sd) return fail(Errc::parse_error, fmt::format("{}: /sequence is not a vector", path.string()));
  const hsize_t frames = (*sd)[0];
  seq.reset();
  if (auto r = read_all(f, path, "sequence", H5T_NATIVE_UINT64, frames, 1, c.seq); !r) return tl::unexpected(r.error());
  if (auto r = read_all(f, path, "timestamps_s", H5T_NATIVE_DOUBLE, frames, 1, c.t_s); !r) return tl::unexpected(r.error());
  if (auto r = read_all(f, path, "spectra", H5T_NATIVE_DOUBLE, frames, pixels, c.counts); !r) return tl::unexpected(r.error());
  c.meta.store_raw = H5Lexists(f, "raw", H5P_DEFAULT) > 0;
  if (c.meta.store_raw)
    if (auto r = read_all(f, path, "raw", H5T_NATIVE_UINT16, frames, pixels, c.raw); !r) return tl::unexpected(r.error());
  return c;
}

}  // namespace ramanbench::core::series
