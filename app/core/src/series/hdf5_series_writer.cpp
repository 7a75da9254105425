// The HDF5 series writer (layout in series_writer.hpp). Frames are collected in contiguous
// block buffers; each block is one hyperslab write per dataset followed by H5Fflush, so
// between blocks the file on disk is complete and the library holds nothing unwritten.
//
// A full disk must not cost the frames already written. HDF5 rewrites its superblock (which
// records the end of the file) in place at offset 0, so a flush that runs out of space after
// that write leaves a file the library refuses to open ("truncated file"). So the space a
// block needs is reserved with posix_fallocate before the library touches the file: when the
// disk is full that reservation fails and the file stays as the last block left it. HDF5
// accepts a file longer than its recorded end and allocates from that end, i.e. into the
// reserved space; close truncates the file to the recorded end again.
#include <fcntl.h>
#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "hdf5_support.hpp"
#include "posix_file.hpp"
#include "ramanbench/core/series/series_writer.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::core::series {

namespace {

constexpr std::string_view k_format = "ramanbench-series-1";

bool write_string_attr(hid_t obj, const char* name, const std::string& value) {
  h5::Id type(H5Tcopy(H5T_C_S1));
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) return false;
  h5::Id space(H5Screate(H5S_SCALAR));
  h5::Id attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const char* p = value.c_str();
  return attr.valid() && H5Awrite(attr.get(), type.get(), &p) >= 0;
}

bool write_double_attr(hid_t obj, const char* name, double value) {
  h5::Id space(H5Screate(H5S_SCALAR));
  h5::Id attr(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  return attr.valid() && H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) >= 0;
}

// An extendible chunked dataset of `rank` 1 ([frames]) or 2 ([frames x pixels]).
h5::Id create_extendible(hid_t file, const char* name, hid_t file_type, int rank, hsize_t pixels, hsize_t chunk_rows) {
  const std::array<hsize_t, 2> dims{0, pixels};
  const std::array<hsize_t, 2> max{H5S_UNLIMITED, pixels};
  const std::array<hsize_t, 2> chunk{chunk_rows, pixels};
  h5::Id space(H5Screate_simple(rank, dims.data(), max.data()));
  h5::Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (!space.valid() || !dcpl.valid() || H5Pset_chunk(dcpl.get(), rank, chunk.data()) < 0) return h5::Id();
  return h5::Id(H5Dcreate2(file, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
}

// Rows [first, first + rows) of `dataset`, after growing it to first + rows.
bool append_rows(hid_t dataset, hid_t mem_type, int rank, hsize_t first, hsize_t rows, hsize_t pixels, const void* data) {
  const std::array<hsize_t, 2> dims{first + rows, pixels};
  if (H5Dset_extent(dataset, dims.data()) < 0) return false;
  h5::Id file_space(H5Dget_space(dataset));
  const std::array<hsize_t, 2> start{first, 0};
  const std::array<hsize_t, 2> count{rows, pixels};
  if (!file_space.valid() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
    return false;
  h5::Id mem_space(H5Screate_simple(rank, count.data(), nullptr));
  return mem_space.valid() && H5Dwrite(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data) >= 0;
}

class Hdf5SeriesWriter final : public SeriesWriter {
 public:
  Hdf5SeriesWriter(std::filesystem::path path, std::size_t pixels, bool store_raw, std::size_t block)
      : path_(std::move(path)), pixels_(pixels), store_raw_(store_raw), block_(block == 0 ? 1 : block) {
    counts_.reserve(block_ * pixels_);
    if (store_raw_) raw_.reserve(block_ * pixels_);
    seq_.reserve(block_);
    t_.reserve(block_);
  }
  ~Hdf5SeriesWriter() override { (void)close(); }

  // Creates the file and its datasets (holding the library lock).
  Result<void> create(const SeriesMetadata& meta) {
    file_ = h5::Id(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT));
    if (!file_.valid()) return tl::unexpected(h5::error(path_, "cannot create the series file"));
    created_ = true;
    const auto px = static_cast<hsize_t>(pixels_);
    const auto rows = static_cast<hsize_t>(block_);
    spectra_ = create_extendible(file_.get(), "spectra", H5T_IEEE_F64LE, 2, px, rows);
    if (store_raw_) raw_ds_ = create_extendible(file_.get(), "raw", H5T_STD_U16LE, 2, px, rows);
    seq_ds_ = create_extendible(file_.get(), "sequence", H5T_STD_U64LE, 1, 1, rows * 16);
    t_ds_ = create_extendible(file_.get(), "timestamps_s", H5T_IEEE_F64LE, 1, 1, rows * 16);
    if (!spectra_.valid() || (store_raw_ && !raw_ds_.valid()) || !seq_ds_.valid() || !t_ds_.valid())
      return tl::unexpected(h5::error(path_, "cannot create the series datasets"));
    {
      h5::Id space(H5Screate_simple(1, &px, nullptr));
      h5::Id x(H5Dcreate2(file_.get(), "x", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      if (!x.valid() || H5Dwrite(x.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, meta.x.data()) < 0 ||
          !write_string_attr(x.get(), "unit", meta.x_unit))
        return tl::unexpected(h5::error(path_, "cannot write /x"));
    }
    const hid_t root = file_.get();
    bool ok = write_string_attr(root, "format", std::string(k_format)) &&
              write_string_attr(root, "instrument", meta.instrument) && write_string_attr(root, "serial", meta.serial) &&
              write_double_attr(root, "integration_ms", meta.integration_ms) &&
              write_string_attr(root, "start_time_utc", meta.start_time_utc) &&
              write_string_attr(root, "software_version",
                                meta.software_version.empty() ? std::string(k_software) : meta.software_version);
    if (ok && meta.excitation_nm) ok = write_double_attr(root, "excitation_nm", *meta.excitation_nm);
    if (ok && meta.power_mw) ok = write_double_attr(root, "power_mw", *meta.power_mw);
    if (ok) ok = write_string_attr(spectra_.get(), "units", "counts");
    if (ok) ok = write_string_attr(t_ds_.get(), "units", "s since start_time_utc");
    if (!ok) return tl::unexpected(h5::error(path_, "cannot write the series metadata"));
    if (H5Fflush(file_.get(), H5F_SCOPE_LOCAL) < 0) return tl::unexpected(h5::error(path_, "cannot flush"));
    update_size();
    return {};
  }

  Result<void> append(const SeriesFrameView& f) override {
    if (error_) return tl::unexpected(*error_);
    if (!file_.valid()) return fail(Errc::invalid_argument, fmt::format("{}: series file already closed", path_.string()));
    if (f.counts.size() != pixels_ || (store_raw_ && f.raw.size() != pixels_))
      return fail(Errc::invalid_argument, fmt::format("{}: frame {} has {} counts and {} raw values, the series has {} pixels",
                                                      path_.string(), f.seq, f.counts.size(), f.raw.size(), pixels_));
    counts_.insert(counts_.end(), f.counts.begin(), f.counts.end());
    if (store_raw_) raw_.insert(raw_.end(), f.raw.begin(), f.raw.end());
    seq_.push_back(f.seq);
    t_.push_back(f.t_s);
    next_seq_ = f.seq + 1;
    if (seq_.size() >= block_) return flush();
    return {};
  }

  Result<void> flush() override {
    if (error_) return tl::unexpected(*error_);
    if (seq_.empty() || !file_.valid()) return {};
    h5::LibraryLock lock;
    if (auto r = reserve_space(); !r) {
      error_ = Error{r.error().code, fmt::format("{} ({} frames kept)", r.error().message, frames_)};
      return tl::unexpected(*error_);
    }
    const auto first = static_cast<hsize_t>(frames_);
    const auto rows = static_cast<hsize_t>(seq_.size());
    const auto px = static_cast<hsize_t>(pixels_);
    const bool ok = append_rows(spectra_.get(), H5T_NATIVE_DOUBLE, 2, first, rows, px, counts_.data()) &&
                    (!store_raw_ || append_rows(raw_ds_.get(), H5T_NATIVE_UINT16, 2, first, rows, px, raw_.data())) &&
                    append_rows(seq_ds_.get(), H5T_NATIVE_UINT64, 1, first, rows, 1, seq_.data()) &&
                    append_rows(t_ds_.get(), H5T_NATIVE_DOUBLE, 1, first, rows, 1, t_.data()) &&
                    H5Fflush(file_.get(), H5F_SCOPE_LOCAL) >= 0;
    if (!ok) {
      Error e = h5::error(path_, "write failed");
      e.message += fmt::format(" ({} frames kept)", frames_);
      error_ = e;
      // Shrink back to the frames that were complete, so the file's extents name no rows
      // whose data never reached the disk (best effort: the disk may refuse this too).
      for (hid_t ds : {spectra_.get(), raw_ds_.get(), seq_ds_.get(), t_ds_.get()}) {
        if (ds < 0) continue;
        const std::array<hsize_t, 2> dims{first, px};
        (void)H5Dset_extent(ds, dims.data());
      }
      (void)H5Fflush(file_.get(), H5F_SCOPE_LOCAL);
      H5Eclear2(H5E_DEFAULT);
      return tl::unexpected(*error_);
    }
    frames_ += seq_.size();
    counts_.clear();
    raw_.clear();
    seq_.clear();
    t_.clear();
    update_size();
    return {};
  }

  Result<void> close() override {
    if (!file_.valid()) return error_ ? Result<void>(tl::unexpected(*error_)) : Result<void>{};
    auto r = flush();
    h5::LibraryLock lock;
    hsize_t end = 0;
    const bool known_end = H5Fget_filesize(file_.get(), &end) >= 0;
    spectra_.reset();
    raw_ds_.reset();
    seq_ds_.reset();
    t_ds_.reset();
    const herr_t rc = file_.reset();
    // Hand back the space reserved and not used (the file closed consistent at `end`).
    if (rc >= 0 && known_end && reserve_fd_ >= 0 && ::ftruncate(reserve_fd_, static_cast<off_t>(end)) == 0) bytes_ = end;
    if (reserve_fd_ >= 0) ::close(reserve_fd_);
    reserve_fd_ = -1;
    if (!r) return r;
    if (rc < 0) return tl::unexpected(h5::error(path_, "close failed"));
    return {};
  }

  [[nodiscard]] const std::filesystem::path& path() const override { return path_; }
  [[nodiscard]] std::uint64_t frames_written() const override { return frames_; }
  [[nodiscard]] std::uint64_t bytes_written() const override { return bytes_; }
  [[nodiscard]] std::uint64_t pending_frames() const override { return seq_.size(); }
  [[nodiscard]] bool created() const { return created_; }
  [[nodiscard]] std::uint64_t next_sequence() const override { return next_seq_; }

 private:
  // Makes sure the file has room past HDF5's recorded end for the block in hand: its chunks
  // and a generous allowance for the B-tree nodes and object headers a flush may add.
  Result<void> reserve_space() {
    if (reserve_fd_ < 0) {
      reserve_fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (reserve_fd_ < 0) return tl::unexpected(errno_error(path_, "cannot open to reserve space", errno));
    }
    hsize_t end = 0;
    if (H5Fget_filesize(file_.get(), &end) < 0) return tl::unexpected(h5::error(path_, "cannot read the file size"));
    const std::uint64_t rows = seq_.size();
    const std::uint64_t need = rows * pixels_ * (sizeof(double) + (store_raw_ ? sizeof(std::uint16_t) : 0)) +
                               2 * block_ * 16 * sizeof(double) + 64 * 1024;
    struct stat st {};
    if (::fstat(reserve_fd_, &st) != 0) return tl::unexpected(errno_error(path_, "cannot stat", errno));
    const std::uint64_t target = end + need;
    if (static_cast<std::uint64_t>(st.st_size) >= target) return {};
    const int rc = ::posix_fallocate(reserve_fd_, 0, static_cast<off_t>(target));
    if (rc != 0) {
      // Give back what a partial reservation took, so the file ends where HDF5 expects.
      (void)::ftruncate(reserve_fd_, std::max(st.st_size, static_cast<off_t>(end)));
      return tl::unexpected(errno_error(path_, "no space for the next block", rc));
    }
    return {};
  }

  void update_size() {
    hsize_t size = 0;
    if (H5Fget_filesize(file_.get(), &size) >= 0) bytes_ = size;
  }

  std::filesystem::path path_;
  std::size_t pixels_;
  bool store_raw_;
  std::size_t block_;
  h5::Id file_, spectra_, raw_ds_, seq_ds_, t_ds_;
  std::vector<double> counts_;
  std::vector<std::uint16_t> raw_;
  std::vector<std::uint64_t> seq_;
  std::vector<double> t_;
  std::uint64_t frames_ = 0;
  std::uint64_t bytes_ = 0;
  std::uint64_t next_seq_ = 0;
  std::optional<Error> error_;
  int reserve_fd_ = -1;
  bool created_ = false;
};

}  // namespace

Result<std::unique_ptr<SeriesWriter>> open_hdf5_series_writer(const std::filesystem::path& path, const SeriesMetadata& meta,
                                                              const SeriesWriterOptions& options) {
  if (meta.x.empty()) return fail(Errc::invalid_argument, fmt::format("{}: series metadata has no x axis", path.string()));
  if (options.resume && std::filesystem::exists(path))
    return fail(Errc::unsupported, fmt::format("{}: HDF5 series are not continued; start a new file", path.string()));
  auto w = std::make_unique<Hdf5SeriesWriter>(path, meta.x.size(), meta.store_raw, options.block_frames);
  Result<void> r;
  {
    h5::LibraryLock lock;
    r = w->create(meta);
  }
  if (!r) {
    const bool ours = w->created();  // never remove a file that was there before
    w.reset();
    std::error_code ec;
    if (ours) std::filesystem::remove(path, ec);
    return tl::unexpected(r.error());
  }
  return std::unique_ptr<SeriesWriter>(std::move(w));
}

}  // namespace ramanbench::core::series
