// What a batch run keeps in its output folder besides the spectra (docs/files.md): the
// journal (one record per spectrum written, events) and summary.csv. A new run refuses a folder
// that holds one; a resume checks the plan's hash, removes unfinished temporary files and
// keeps the journaled steps whose files are all complete.
//
// Thread contract: the runner's thread only.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ramanbench/core/batch/journal.hpp"
#include "ramanbench/core/batch/plan.hpp"
#include "ramanbench/core/batch/summary.hpp"

namespace ramanbench::core::batch {

class RunRecord {
 public:
  // Creates the folder's journal, or (resume) reads it back.
  static Result<RunRecord> open(const std::filesystem::path& out_dir, bool resume, const Plan& plan,
                                const std::vector<Step>& steps, const std::function<void(const std::string&)>& log);

  // Journal record, a group commit when due, then the summary row (a copy of the journal).
  Result<void> record(const SummaryRow& row, std::chrono::milliseconds sync_interval);
  // Flushes the spectra files and journal records together (one syncfs).
  Result<void> sync(bool force, std::chrono::milliseconds sync_interval);
  // summary.csv from every done step, atomically.
  Result<void> write_summary() const;
  void event(const std::string& kind, const std::string& text) { (void)journal_->record_event(kind, text); }

  [[nodiscard]] const std::map<std::size_t, SummaryRow>& done() const { return done_; }
  [[nodiscard]] const std::filesystem::path& out_dir() const { return out_dir_; }

 private:
  explicit RunRecord(std::filesystem::path out_dir) : out_dir_(std::move(out_dir)) {}
  Result<void> append_summary(const SummaryRow& row) const;

  std::filesystem::path out_dir_;
  std::unique_ptr<Journal> journal_;
  std::map<std::size_t, SummaryRow> done_;
  std::chrono::steady_clock::time_point last_sync_ = std::chrono::steady_clock::now();
};

}  // namespace ramanbench::core::batch
