// The run journal: JSON lines appended with O_APPEND. A crash can
// only tear the last line, which readers ignore and append_to() cuts off before appending.
#include "ramanbench/core/batch/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::core::batch {
namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> optional_of(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

json row_json(const SummaryRow& r) {
  return json{{"type", "done"},
              {"step", r.step},
              {"sample", r.sample},
              {"excitation_nm", r.excitation_nm},
              {"repeat", r.repeat},
              {"file", r.file},
              {"files", r.files},
              {"integration_ms", r.integration_ms},
              {"accumulations", r.accumulations},
              {"power_mw", r.power_mw},
              {"power_at_sample_mw", optional_json(r.power_at_sample_mw)},
              {"peak_position", optional_json(r.peak_position)},
              {"peak_height", optional_json(r.peak_height)},
              {"peak_snr", optional_json(r.peak_snr)},
              {"baseline_converged", r.baseline_converged ? json(*r.baseline_converged) : json(nullptr)},
              {"spectrometer", r.spectrometer},
              {"timestamp_utc", r.timestamp_utc}};
}

SummaryRow row_of(const json& j) {
  SummaryRow r;
  r.step = j.at("step").get<std::size_t>();
  r.sample = j.at("sample").get<std::string>();
  r.excitation_nm = j.at("excitation_nm").get<double>();
  r.repeat = j.at("repeat").get<int>();
  r.file = j.at("file").get<std::string>();
  r.files = j.at("files").get<std::vector<std::string>>();
  r.integration_ms = j.at("integration_ms").get<double>();
  r.accumulations = j.at("accumulations").get<int>();
  r.power_mw = j.at("power_mw").get<double>();
  r.power_at_sample_mw = optional_of(j, "power_at_sample_mw");
  r.peak_position = optional_of(j, "peak_position");
  r.peak_height = optional_of(j, "peak_height");
  r.peak_snr = optional_of(j, "peak_snr");
  if (j.contains("baseline_converged") && j["baseline_converged"].is_boolean())
    r.baseline_converged = j["baseline_converged"].get<bool>();
  r.spectrometer = j.value("spectrometer", std::string());
  r.timestamp_utc = j.value("timestamp_utc", std::string());
  return r;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

Result<JournalState> read_journal(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail(Errc::not_found, fmt::format("{}: no journal", path.string()));
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  JournalState st;
  std::size_t pos = 0;
  int line_no = 0;
  bool header = false;
  while (pos < text->size()) {
    const auto nl = text->find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {  // no newline: the append was cut short
      st.torn_tail = true;
      break;
    }
    const std::string_view line(text->data() + pos, nl - pos);
    pos = nl + 1;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      if (pos >= text->size()) {
        st.torn_tail = true;
        break;
      }
      return fail(Errc::parse_error, fmt::format("{}:{}: not a journal record", path.string(), line_no));
    }
    const auto type = j.value("type", std::string());
    try {
      if (type == "header") {
        st.plan_hash = std::stoull(j.at("plan_hash").get<std::string>(), nullptr, 16);
        st.total_steps = j.at("total").get<std::size_t>();
        header = true;
      } else if (type == "done") {
        auto r = row_of(j);
        st.done[r.step] = std::move(r);
      }
    } catch (const std::exception& e) {
      return fail(Errc::parse_error, fmt::format("{}:{}: bad {} record: {}", path.string(), line_no, type, e.what()));
    }
  }
  if (!header) return fail(Errc::parse_error, fmt::format("{}: no header record (not a run journal)", path.string()));
  return st;
}

Journal::Journal(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::unique_ptr<Journal>> Journal::create(const std::filesystem::path& path, std::uint64_t plan_hash,
                                                 std::size_t total_steps, const std::string& plan_name) {
  // The journal appears with its header or not at all: the header goes to a temporary file,
  // which link(2) gives the journal's name only if that name is free (a kill between creating
  // the file and writing its header would leave an empty journal that neither a new run nor
  // --resume could take). The temporary is named as every writer's (.NAME.tmp-PID-RANDOM).
  const json h{{"type", "header"},     {"version", 1},
               {"plan", plan_name},    {"plan_hash", fmt::format("{:016x}", plan_hash)},
               {"total", total_steps}, {"created_utc", spectra::utc_now_iso8601()}};
  const std::string line = h.dump() + "\n";
  const std::filesystem::path tmp = ramanbench::temp_path_for(path);
  const int tfd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (tfd < 0)
    return fail(Errc::io_error, fmt::format("{}: cannot create the journal: {}", path.string(), errno_text()));
  const bool written = ::write(tfd, line.data(), line.size()) == static_cast<ssize_t>(line.size()) && ::fsync(tfd) == 0;
  const int write_errno = errno;
  ::close(tfd);
  if (!written) {
    ::unlink(tmp.c_str());
    return fail(Errc::io_error,
                fmt::format("{}: cannot write the journal: {}", path.string(), std::strerror(write_errno)));
  }
  const bool linked = ::link(tmp.c_str(), path.c_str()) == 0;
  const int link_errno = errno;
  ::unlink(tmp.c_str());
  if (!linked)
    return fail(Errc::io_error,
                fmt::format("{}: cannot create the journal: {}", path.string(), std::strerror(link_errno)));
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return fail(Errc::io_error, fmt::format("{}: cannot open the journal: {}", path.string(), errno_text()));
  std::unique_ptr<Journal> j(new Journal(fd, path));
  // The journal's directory entry must survive a crash too.
  const int dir =
      ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return j;
}

Result<std::unique_ptr<Journal>> Journal::append_to(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const auto last_nl = text->rfind('\n');
  const std::size_t keep = last_nl == std::string::npos ? 0 : last_nl + 1;
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return fail(Errc::io_error, fmt::format("{}: cannot open the journal: {}", path.string(), errno_text()));
  if (keep < text->size()) {
    if (::ftruncate(fd, static_cast<off_t>(keep)) != 0 || ::fsync(fd) != 0) {
      const auto msg = errno_text();
      ::close(fd);
      return fail(Errc::io_error, fmt::format("{}: cannot cut the torn last record: {}", path.string(), msg));
    }
  }
  return std::unique_ptr<Journal>(new Journal(fd, path));
}

Result<void> Journal::append_line(const std::string& line, bool sync) {
  std::string buf = line;
  buf += '\n';
  const char* p = buf.data();
  std::size_t left = buf.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(Errc::io_error, fmt::format("{}: journal write failed: {}", path_.string(), errno_text()));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (sync && ::fdatasync(fd_) != 0)
    return fail(Errc::io_error, fmt::format("{}: journal flush failed: {}", path_.string(), errno_text()));
  return {};
}

Result<void> Journal::record_done(const SummaryRow& row, bool sync) {
  // The spectrometer column holds the device's own text, which need not be UTF-8.
  return append_line(row_json(row).dump(-1, ' ', false, json::error_handler_t::replace), sync);
}

Result<void> Journal::record_event(const std::string& kind, const std::string& message) {
  const json e{{"type", "event"}, {"kind", kind}, {"message", message}, {"time_utc", spectra::utc_now_iso8601()}};
  return append_line(e.dump(-1, ' ', false, json::error_handler_t::replace), false);
}

}  // namespace ramanbench::core::batch
