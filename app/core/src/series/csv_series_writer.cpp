// The appendable by-row CSV series writer: the header once, then rows collected into one
// string and written with a single write per block, so a kill leaves whole rows (and at most
// one cut row, which readers ignore and resume truncates).
#include <fmt/core.h>

#include <charconv>

#include "csv_series_format.hpp"
#include "posix_file.hpp"
#include "ramanbench/core/series/series_writer.hpp"
#include "series_continuation.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::core::series {

namespace csv {

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_number(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

Result<std::string> format_header(const std::filesystem::path& path, const SeriesMetadata& meta) {
  if (meta.x.empty())
    return fail(Errc::invalid_argument, fmt::format("{}: series metadata has no x axis", path.string()));
  std::string out;
  out += k_magic;
  out += '\n';
  const auto field = [&](std::string_view key, std::string_view value) -> Result<void> {
    if (value.find_first_of("\r\n") != std::string_view::npos)
      return fail(Errc::invalid_argument, fmt::format("{}: metadata {} holds a line break", path.string(), key));
    out += fmt::format("# {}: {}\n", key, value);
    return {};
  };
  const auto number = [](double v) {
    std::string s;
    append_number(s, v);
    return s;
  };
  Result<void> r = field("format", k_format);
  if (r) r = field("instrument", meta.instrument);
  if (r) r = field("serial", meta.serial);
  if (r) r = field("integration_ms", number(meta.integration_ms));
  if (r && meta.excitation_nm) r = field("excitation_nm", number(*meta.excitation_nm));
  if (r && meta.power_mw) r = field("power_mw", number(*meta.power_mw));
  if (r) r = field("start_time_utc", meta.start_time_utc);
  if (r) r = field("software_version", meta.software_version.empty() ? std::string(k_software) : meta.software_version);
  if (r) r = field("pixels", std::to_string(meta.x.size()));
  if (r) r = field("x_unit", meta.x_unit);
  if (!r) return tl::unexpected(r.error());
  out += "seq,t_s";
  for (double x : meta.x) {
    out += ',';
    append_number(out, x);
  }
  out += '\n';
  return out;
}

}  // namespace csv

namespace {

class CsvSeriesWriter final : public SeriesWriter {
 public:
  CsvSeriesWriter(PosixFile file, std::filesystem::path path, std::size_t pixels, SeriesWriterOptions options,
                  std::uint64_t bytes, std::uint64_t next_seq)
      : file_(std::move(file)),
        path_(std::move(path)),
        pixels_(pixels),
        options_(options),
        bytes_(bytes),
        next_seq_(next_seq) {
    if (options_.block_frames == 0) options_.block_frames = 1;
    buffer_.reserve(options_.block_frames * pixels_ * 12);
  }
  ~CsvSeriesWriter() override { (void)close(); }

  Result<void> append(const SeriesFrameView& f) override {
    if (error_) return tl::unexpected(*error_);
    if (!file_.is_open())
      return fail(Errc::invalid_argument, fmt::format("{}: series file already closed", path_.string()));
    if (f.counts.size() != pixels_)
      return fail(Errc::invalid_argument, fmt::format("{}: frame {} has {} values, the series has {} pixels",
                                                      path_.string(), f.seq, f.counts.size(), pixels_));
    csv::append_number(buffer_, f.seq);
    buffer_ += ',';
    csv::append_number(buffer_, f.t_s);
    for (double v : f.counts) {
      buffer_ += ',';
      csv::append_number(buffer_, v);
    }
    buffer_ += '\n';
    ++pending_;
    next_seq_ = f.seq + 1;
    if (pending_ >= options_.block_frames) return flush();
    return {};
  }

  Result<void> flush() override {
    if (error_) return tl::unexpected(*error_);
    if (pending_ == 0) return {};
    if (auto r = file_.write_all(buffer_); !r) {
      // Cut back to the last whole block so the file ends with a complete row.
      (void)file_.truncate(bytes_);
      error_ = Error{r.error().code, fmt::format("{} ({} frames kept)", r.error().message, frames_)};
      return tl::unexpected(*error_);
    }
    bytes_ += buffer_.size();
    frames_ += pending_;
    pending_ = 0;
    buffer_.clear();
    return {};
  }

  Result<void> close() override {
    if (!file_.is_open()) return error_ ? Result<void>(tl::unexpected(*error_)) : Result<void>{};
    auto r = flush();
    auto c = file_.close();
    if (!r) return r;
    return c;
  }

  [[nodiscard]] const std::filesystem::path& path() const override { return path_; }
  [[nodiscard]] std::uint64_t frames_written() const override { return frames_; }
  [[nodiscard]] std::uint64_t bytes_written() const override { return bytes_; }
  [[nodiscard]] std::uint64_t pending_frames() const override { return pending_; }
  [[nodiscard]] std::uint64_t next_sequence() const override { return next_seq_; }
  [[nodiscard]] const std::optional<SeriesContinuation>& continuation() const override { return continuation_; }
  void set_continuation(SeriesContinuation c) { continuation_ = std::move(c); }

 private:
  PosixFile file_;
  std::filesystem::path path_;
  std::size_t pixels_;
  SeriesWriterOptions options_;
  std::string buffer_;
  std::uint64_t pending_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t bytes_;
  std::uint64_t next_seq_;
  std::optional<Error> error_;
  std::optional<SeriesContinuation> continuation_;
};

// Continues an existing series: same column row, cut last line removed.
Result<std::unique_ptr<SeriesWriter>> resume_csv(const std::filesystem::path& path, const SeriesMetadata& meta,
                                                 const SeriesWriterOptions& options) {
  auto existing = read_csv_series(path);
  if (!existing) return tl::unexpected(existing.error());
  if (auto same = check_same_series(path, existing->meta, meta, false); !same) return tl::unexpected(same.error());
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::size_t column_row = text->find("\nseq,t_s");
  const std::size_t header_end = column_row == std::string::npos ? std::string::npos : text->find('\n', column_row + 1);
  if (header_end == std::string::npos) return fail(Errc::parse_error, fmt::format("{}: no column row", path.string()));
  const std::size_t last_newline = text->rfind('\n');
  const std::uint64_t keep = last_newline + 1;
  auto file = PosixFile::open_existing(path);
  if (!file) return tl::unexpected(file.error());
  if (auto t = file->truncate(keep); !t) return tl::unexpected(t.error());
  const std::uint64_t next = existing->seq.empty() ? 0 : existing->seq.back() + 1;
  auto w = std::make_unique<CsvSeriesWriter>(std::move(*file), path, meta.x.size(), options, keep, next);
  w->set_continuation({existing->frames(), existing->cut_last_line ? 1u : 0u, existing->meta.start_time_utc,
                       existing->t_s.empty() ? 0.0 : existing->t_s.back()});
  return std::unique_ptr<SeriesWriter>(std::move(w));
}

}  // namespace

Result<std::unique_ptr<SeriesWriter>> open_csv_series_writer(const std::filesystem::path& path,
                                                             const SeriesMetadata& meta,
                                                             const SeriesWriterOptions& options) {
  auto header = csv::format_header(path, meta);
  if (!header) return tl::unexpected(header.error());
  if (options.resume && std::filesystem::exists(path)) return resume_csv(path, meta, options);
  auto file = PosixFile::create_new(path);
  if (!file) return tl::unexpected(file.error());
  if (auto w = file->write_all(*header); !w) {
    (void)file->close();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return tl::unexpected(w.error());
  }
  auto w = std::make_unique<CsvSeriesWriter>(std::move(*file), path, meta.x.size(), options, header->size(), 0);
  return std::unique_ptr<SeriesWriter>(std::move(w));
}

}  // namespace ramanbench::core::series
