// The HDF5 series writer (layout in series_writer.hpp). Frames are collected in contiguous
// block buffers; each block is one hyperslab write per dataset followed by H5Fflush, so
// between blocks the file on disk is complete and the library holds nothing unwritten. The
// file is written in SWMR mode: within a flush the library writes what a pointer names before
// the pointer, so a kill in the middle of one still leaves a file that opens, holding every
// frame of the blocks before (docs/files.md, "Series files after a kill").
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

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include "hdf5_support.hpp"
#include "posix_file.hpp"
#include "ramanbench/core/series/series_writer.hpp"
#include "ramanbench/version.hpp"
#include "series_continuation.hpp"

namespace ramanbench::core::series {

namespace {

constexpr std::string_view k_format = "ramanbench-series-1";

bool write_string_attr(hid_t obj, const char* name, const std::string& value) {
  h5::Id type(H5Tcopy(H5T_C_S1));
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    return false;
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
bool append_rows(hid_t dataset, hid_t mem_type, int rank, hsize_t first, hsize_t rows, hsize_t pixels,
                 const void* data) {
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
    h5::Id fapl = h5::series_fapl();
    file_ = h5::Id(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()));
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
              write_string_attr(root, "instrument", meta.instrument) &&
              write_string_attr(root, "serial", meta.serial) &&
              write_double_attr(root, "integration_ms", meta.integration_ms) &&
              write_string_attr(root, "start_time_utc", meta.start_time_utc) &&
              write_string_attr(root, "software_version",
                                meta.software_version.empty() ? std::string(k_software) : meta.software_version);
    if (ok && meta.excitation_nm) ok = write_double_attr(root, "excitation_nm", *meta.excitation_nm);
    if (ok && meta.power_mw) ok = write_double_attr(root, "power_mw", *meta.power_mw);
    if (ok) ok = write_string_attr(spectra_.get(), "units", "counts");
    if (ok) ok = write_string_attr(t_ds_.get(), "units", "s since start_time_utc");
    if (!ok) return tl::unexpected(h5::error(path_, "cannot write the series metadata"));
    // Every object exists now; from here on only the datasets grow, in SWMR order.
    if (H5Fstart_swmr_write(file_.get()) < 0) return tl::unexpected(h5::error(path_, "cannot start SWMR writing"));
    update_size();
    return {};
  }

  // Continues an existing series (holding the library lock): checks that it describes the
  // same series, cuts the rows a kill during a block write left incomplete (beyond the
  // shortest dataset, or whose sequence number or timestamp does not follow), and appends
  // after the last complete frame.
  Result<void> reopen(const SeriesMetadata& meta) {
    auto refuse = [&](const std::string& why) {
      return fail(Errc::parse_error,
                  fmt::format("{}: cannot continue the series: {}{}", path_.string(), why, k_continue_hint));
    };
    // A killed writer left the "open for writing" mark, and a superblock whose recorded end
    // may precede the last chunks it wrote (inside the space reserved for them): clear the
    // mark and move the end to the file's end, as `h5clear -s --increment=0` would.
    h5::Id fapl = h5::series_fapl(true);
    file_ = h5::Id(H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl.get()));
    if (!file_.valid()) {
      H5Eclear2(H5E_DEFAULT);
      file_ = h5::Id(H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));  // an older-format file
    }
    if (file_.valid() && H5Fincrement_filesize(file_.get(), 0) < 0)
      return tl::unexpected(h5::error(path_, "cannot continue the series: cannot set the end of the file"));
    if (!file_.valid()) {
      Error e = h5::error(path_, "cannot continue the series: HDF5 cannot open the file");
      e.message += k_continue_hint;
      return tl::unexpected(e);
    }
    const hid_t f = file_.get();
    if (h5::read_string_attr(f, "format").value_or("") != k_format)
      return refuse(fmt::format("not a RamanBench series (root attribute format is not {})", k_format));
    SeriesMetadata in_file;
    in_file.serial = h5::read_string_attr(f, "serial").value_or("");
    in_file.integration_ms =
        h5::read_double_attr(f, "integration_ms").value_or(std::numeric_limits<double>::quiet_NaN());
    in_file.start_time_utc = h5::read_string_attr(f, "start_time_utc").value_or("");
    in_file.store_raw = H5Lexists(f, "raw", H5P_DEFAULT) > 0;
    {
      h5::Id x(H5Dopen2(f, "x", H5P_DEFAULT));
      const auto d = x.valid() ? h5::dims_of(x.get()) : std::nullopt;
      if (!d || (*d)[1] != 1) return refuse("no readable /x");
      in_file.x.resize(static_cast<std::size_t>((*d)[0]));
      in_file.x_unit = h5::read_string_attr(x.get(), "unit").value_or("");
      if (H5Dread(x.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, in_file.x.data()) < 0)
        return tl::unexpected(h5::error(path_, "cannot continue the series: cannot read /x"));
    }
    if (auto same = check_same_series(path_, in_file, meta, true); !same) return tl::unexpected(same.error());
    spectra_ = h5::Id(H5Dopen2(f, "spectra", H5P_DEFAULT));
    if (store_raw_) raw_ds_ = h5::Id(H5Dopen2(f, "raw", H5P_DEFAULT));
    seq_ds_ = h5::Id(H5Dopen2(f, "sequence", H5P_DEFAULT));
    t_ds_ = h5::Id(H5Dopen2(f, "timestamps_s", H5P_DEFAULT));
    if (!spectra_.valid() || (store_raw_ && !raw_ds_.valid()) || !seq_ds_.valid() || !t_ds_.valid())
      return refuse("a dataset of the layout is missing (/spectra, /raw, /sequence, /timestamps_s)");
    hsize_t rows = std::numeric_limits<hsize_t>::max();
    hsize_t longest = 0;
    for (hid_t ds : {spectra_.get(), raw_ds_.get(), seq_ds_.get(), t_ds_.get()}) {
      if (ds < 0) continue;
      const auto d = h5::dims_of(ds);
      if (!d) return refuse("a dataset has no simple shape");
      rows = std::min(rows, (*d)[0]);
      longest = std::max(longest, (*d)[0]);
    }
    const auto sd = h5::dims_of(spectra_.get());
    if ((*sd)[1] != pixels_)
      return refuse(fmt::format("/spectra has {} columns, the device {} pixels", (*sd)[1], pixels_));
    std::vector<std::uint64_t> seq(static_cast<std::size_t>(rows));
    std::vector<double> t(static_cast<std::size_t>(rows));
    if (rows > 0) {
      const hsize_t count = rows;
      h5::Id mem(H5Screate_simple(1, &count, nullptr));
      for (auto [ds, type, data] : {std::tuple{seq_ds_.get(), H5T_NATIVE_UINT64, static_cast<void*>(seq.data())},
                                    std::tuple{t_ds_.get(), H5T_NATIVE_DOUBLE, static_cast<void*>(t.data())}}) {
        h5::Id space(H5Dget_space(ds));
        const hsize_t start = 0;
        if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) < 0 ||
            H5Dread(ds, type, mem.get(), space.get(), H5P_DEFAULT, data) < 0)
          return tl::unexpected(
              h5::error(path_, "cannot continue the series: cannot read /sequence and /timestamps_s"));
      }
    }
    const std::size_t keep = h5::complete_rows(seq, t);
    if (keep != longest) {
      for (hid_t ds : {spectra_.get(), raw_ds_.get(), seq_ds_.get(), t_ds_.get()}) {
        if (ds < 0) continue;
        const std::array<hsize_t, 2> dims{keep, static_cast<hsize_t>(pixels_)};
        if (H5Dset_extent(ds, dims.data()) < 0)
          return tl::unexpected(h5::error(path_, "cannot continue the series: cannot cut the incomplete rows"));
      }
      if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0)
        return tl::unexpected(h5::error(path_, "cannot continue the series: flush"));
    }
    // A file of the older format (superblock before version 3) continues without SWMR.
    if (H5Fstart_swmr_write(f) < 0) H5Eclear2(H5E_DEFAULT);
    base_ = keep;
    next_seq_ = keep > 0 ? seq[keep - 1] + 1 : 0;
    continuation_ = SeriesContinuation{keep, longest - keep, in_file.start_time_utc, keep > 0 ? t[keep - 1] : 0.0};
    update_size();
    return {};
  }

  Result<void> append(const SeriesFrameView& f) override {
    if (error_) return tl::unexpected(*error_);
    if (!file_.valid())
      return fail(Errc::invalid_argument, fmt::format("{}: series file already closed", path_.string()));
    if (f.counts.size() != pixels_ || (store_raw_ && f.raw.size() != pixels_))
      return fail(Errc::invalid_argument,
                  fmt::format("{}: frame {} has {} counts and {} raw values, the series has {} pixels", path_.string(),
                              f.seq, f.counts.size(), f.raw.size(), pixels_));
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
      error_ = Error{r.error().code, fmt::format("{} ({} frames kept)", r.error().message, base_ + frames_)};
      return tl::unexpected(*error_);
    }
    const auto first = static_cast<hsize_t>(base_ + frames_);
    const auto rows = static_cast<hsize_t>(seq_.size());
    const auto px = static_cast<hsize_t>(pixels_);
    const bool ok = append_rows(spectra_.get(), H5T_NATIVE_DOUBLE, 2, first, rows, px, counts_.data()) &&
                    (!store_raw_ || append_rows(raw_ds_.get(), H5T_NATIVE_UINT16, 2, first, rows, px, raw_.data())) &&
                    append_rows(seq_ds_.get(), H5T_NATIVE_UINT64, 1, first, rows, 1, seq_.data()) &&
                    append_rows(t_ds_.get(), H5T_NATIVE_DOUBLE, 1, first, rows, 1, t_.data()) &&
                    H5Fflush(file_.get(), H5F_SCOPE_LOCAL) >= 0;
    if (!ok) {
      Error e = h5::error(path_, "write failed");
      e.message += fmt::format(" ({} frames kept)", base_ + frames_);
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
    if (rc >= 0 && known_end && reserve_fd_ >= 0 && ::ftruncate(reserve_fd_, static_cast<off_t>(end)) == 0)
      bytes_ = end;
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
  [[nodiscard]] const std::optional<SeriesContinuation>& continuation() const override { return continuation_; }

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
  std::uint64_t base_ = 0;    // rows the file held before this writer (a resume)
  std::uint64_t frames_ = 0;  // rows this writer wrote
  std::uint64_t bytes_ = 0;
  std::uint64_t next_seq_ = 0;
  std::optional<Error> error_;
  int reserve_fd_ = -1;
  bool created_ = false;
  std::optional<SeriesContinuation> continuation_;
};

}  // namespace

Result<std::unique_ptr<SeriesWriter>> open_hdf5_series_writer(const std::filesystem::path& path,
                                                              const SeriesMetadata& meta,
                                                              const SeriesWriterOptions& options) {
  if (meta.x.empty())
    return fail(Errc::invalid_argument, fmt::format("{}: series metadata has no x axis", path.string()));
  auto w = std::make_unique<Hdf5SeriesWriter>(path, meta.x.size(), meta.store_raw, options.block_frames);
  const bool resume = options.resume && std::filesystem::exists(path);
  Result<void> r;
  {
    h5::LibraryLock lock;
    r = resume ? w->reopen(meta) : w->create(meta);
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
