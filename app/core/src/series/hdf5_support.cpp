// HDF5 ids, the library lock and error messages (hdf5_support.hpp).
#include "hdf5_support.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ramanbench::core::series::h5 {

std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}

LibraryLock::LibraryLock() : lock_(library_mutex()) { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

herr_t Id::reset() {
  if (id_ < 0) return 0;
  herr_t rc = 0;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: rc = H5Fclose(id_); break;
    case H5I_DATASET: rc = H5Dclose(id_); break;
    case H5I_DATASPACE: rc = H5Sclose(id_); break;
    case H5I_DATATYPE: rc = H5Tclose(id_); break;
    case H5I_ATTR: rc = H5Aclose(id_); break;
    case H5I_GENPROP_LST: rc = H5Pclose(id_); break;
    case H5I_GROUP: rc = H5Gclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
  return rc;
}

std::optional<std::string> read_string_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Id attr(H5Aopen(obj, name, H5P_DEFAULT));
  Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  char* p = nullptr;
  if (!attr.valid() || H5Aread(attr.get(), type.get(), &p) < 0 || !p) return std::nullopt;
  std::string s(p);
  H5free_memory(p);
  return s;
}

std::optional<double> read_double_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Id attr(H5Aopen(obj, name, H5P_DEFAULT));
  double v = 0;
  if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) return std::nullopt;
  return v;
}

std::optional<std::array<hsize_t, 2>> dims_of(hid_t dataset) {
  Id space(H5Dget_space(dataset));
  std::array<hsize_t, 2> d{0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), d.data(), nullptr) < 0) return std::nullopt;
  return d;
}

Id series_fapl(bool clear_status_flags) {
  Id fapl(H5Pcreate(H5P_FILE_ACCESS));
  if (!fapl.valid() || H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0) return Id();
  if (clear_status_flags) {
    // A property of the file-access class that h5clear sets; it has no setter of its own.
    hbool_t clear = true;
    if (H5Pset(fapl.get(), "clear_status_flags", &clear) < 0) return Id();
  }
  return fapl;
}

Id open_for_reading(const std::filesystem::path& path, bool* unclosed) {
  if (unclosed) *unclosed = false;
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (file.valid()) return file;
  Id fapl = series_fapl();
  Id swmr(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get()));
  if (!swmr.valid()) {
    // Report why the plain open failed, not the SWMR retry.
    H5Eclear2(H5E_DEFAULT);
    (void)Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    return Id();
  }
  H5Eclear2(H5E_DEFAULT);
  if (unclosed) *unclosed = true;
  return swmr;
}

bool read_rows(hid_t dataset, hid_t mem_type, hsize_t rows, hsize_t cols, void* out) {
  if (rows == 0) return true;
  Id space(H5Dget_space(dataset));
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 1 || rank > 2) return false;
  const std::array<hsize_t, 2> start{0, 0};
  const std::array<hsize_t, 2> count{rows, cols};
  Id mem(H5Screate_simple(rank, count.data(), nullptr));
  return mem.valid() &&
         H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) >= 0 &&
         H5Dread(dataset, mem_type, mem.get(), space.get(), H5P_DEFAULT, out) >= 0;
}

std::size_t complete_rows(const std::vector<std::uint64_t>& seq, const std::vector<double>& t_s) {
  const std::size_t n = std::min(seq.size(), t_s.size());
  std::size_t keep = 0;
  while (keep < n && std::isfinite(t_s[keep]) &&
         (keep == 0 || (seq[keep] > seq[keep - 1] && t_s[keep] >= t_s[keep - 1])))
    ++keep;
  return keep;
}

namespace {

herr_t collect(unsigned /*n*/, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  out->emplace_back(e->desc ? e->desc : "");
  return 0;
}

}  // namespace

Error error(const std::filesystem::path& path, std::string_view what, Errc code) {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect, &descs);
  H5Eclear2(H5E_DEFAULT);
  // The innermost entry of a failed write is the file driver's, with the system's reason:
  // "... errno = 28, error message = 'No space left on device', ...".
  std::string reason;
  for (const auto& d : descs) {
    const auto at = d.find("error message = '");
    if (at != std::string::npos) {
      const auto start = at + 17;
      reason = d.substr(start, d.find('\'', start) - start);
      break;
    }
  }
  if (reason.empty() && !descs.empty()) reason = descs.front();
  if (reason.empty()) reason = "HDF5 call failed";
  return Error{code, fmt::format("{}: {}: {}", path.string(), what, reason)};
}

}  // namespace ramanbench::core::series::h5
