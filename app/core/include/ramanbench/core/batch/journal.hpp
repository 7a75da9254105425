// The run journal (DIR/journal.jsonl): append-only, one JSON line per event; a step's record
// is appended only after its files are atomically in place, and reaches the disk with them. A header line carries the plan hash; a
// torn last line (crash mid-append) is ignored. --resume reads it to skip done steps.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "ramanbench/core/batch/summary.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::core::batch {

struct JournalState {
  std::uint64_t plan_hash = 0;
  std::size_t total_steps = 0;
  std::map<std::size_t, SummaryRow> done;  // by step index; a later record of a step wins
  bool torn_tail = false;                  // the last line was incomplete and was ignored
};

// Reads a journal; not_found when there is none.
Result<JournalState> read_journal(const std::filesystem::path& path);

class Journal {
 public:
  // Creates a new journal with its header (fails if one exists), or opens one for appending
  // after truncating a torn tail.
  static Result<std::unique_ptr<Journal>> create(const std::filesystem::path& path, std::uint64_t plan_hash,
                                                 std::size_t total_steps, const std::string& plan_name);
  static Result<std::unique_ptr<Journal>> append_to(const std::filesystem::path& path);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // One done step, appended (made durable by the runner's group commit, or with sync).
  Result<void> record_done(const SummaryRow& row, bool sync = false);
  // Free-form events (start, resume, fault, stop), not fsync'd.
  Result<void> record_event(const std::string& kind, const std::string& message);

 private:
  Journal(int fd, std::filesystem::path path);
  Result<void> append_line(const std::string& line, bool sync);
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace ramanbench::core::batch
