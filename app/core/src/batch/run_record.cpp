// The batch run's journal and summary (run_record.hpp).
#include "run_record.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "ramanbench/base/atomic_file.hpp"
#include "step_files.hpp"

namespace ramanbench::core::batch {

namespace fs = std::filesystem;

Result<RunRecord> RunRecord::open(const fs::path& out_dir, bool resume, const Plan& plan,
                                  const std::vector<Step>& steps, const std::function<void(const std::string&)>& log) {
  RunRecord rec(out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    return fail(Errc::io_error, fmt::format("{}: cannot create the output folder: {}", out_dir.string(),
                                            ec ? ec.message() : "not a folder"));
  const auto jpath = out_dir / "journal.jsonl";
  if (!resume) {
    if (fs::exists(jpath, ec))
      return fail(
          Errc::invalid_argument,
          fmt::format("{}: already holds a run (journal.jsonl); use --resume or another --out", out_dir.string()));
    auto j = Journal::create(jpath, plan.hash, steps.size(), plan.name);
    if (!j) return tl::unexpected(j.error());
    rec.journal_ = std::move(*j);
    if (auto w = rec.write_summary(); !w) return tl::unexpected(w.error());
    return rec;
  }
  auto st = read_journal(jpath);
  if (!st) {
    if (st.error().code == Errc::not_found)
      return fail(Errc::not_found, fmt::format("{}: nothing to resume (no journal.jsonl)", out_dir.string()));
    return tl::unexpected(st.error());
  }
  if (st->plan_hash != plan.hash || st->total_steps != steps.size())
    return fail(
        Errc::invalid_argument,
        fmt::format("{}: the journal belongs to another plan (hash {:016x}, {} spectra; this plan {:016x}, {} spectra)",
                    out_dir.string(), st->plan_hash, st->total_steps, plan.hash, steps.size()));
  for (const auto& t : leftover_temp_files(out_dir)) {
    fs::remove(t, ec);
    log(fmt::format("removed the unfinished file {}", t.filename().string()));
  }
  for (auto& [i, row] : st->done) {
    if (i >= steps.size() || row.file != steps[i].stem) continue;
    bool complete = !row.files.empty();
    for (const auto& f : row.files)
      complete = complete && fs::is_regular_file(out_dir / f, ec) && fs::file_size(out_dir / f, ec) > 0;
    if (complete)
      rec.done_.emplace(i, std::move(row));
    else
      log(fmt::format("{}: files incomplete, taking it again", steps[i].stem));
  }
  auto j = Journal::append_to(jpath);
  if (!j) return tl::unexpected(j.error());
  rec.journal_ = std::move(*j);
  rec.event("resume", fmt::format("{} of {} spectra done", rec.done_.size(), steps.size()));
  if (auto w = rec.write_summary(); !w) return tl::unexpected(w.error());
  return rec;
}

Result<void> RunRecord::record(const SummaryRow& row, std::chrono::milliseconds sync_interval) {
  if (auto j = journal_->record_done(row); !j) return j;
  if (auto fl = sync(false, sync_interval); !fl) return fl;
  // The summary row is a convenience copy of the journal; a resume rebuilds the file.
  if (auto a = append_summary(row); !a) return a;
  done_.emplace(row.step, row);
  return {};
}

Result<void> RunRecord::sync(bool force, std::chrono::milliseconds sync_interval) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_sync_ < sync_interval) return {};
  last_sync_ = now;
  return StepFiles(out_dir_).flush();
}

Result<void> RunRecord::write_summary() const {
  std::vector<SummaryRow> rows;
  rows.reserve(done_.size());
  for (const auto& [i, r] : done_) rows.push_back(r);
  return write_file_atomic(out_dir_ / "summary.csv", format_summary(rows));
}

Result<void> RunRecord::append_summary(const SummaryRow& row) const {
  const auto path = out_dir_ / "summary.csv";
  std::FILE* f = std::fopen(path.c_str(), "ae");
  if (!f) return fail(Errc::io_error, fmt::format("{}: cannot append: {}", path.string(), std::strerror(errno)));
  const auto line = format_summary_row(row) + "\n";
  const bool ok = std::fwrite(line.data(), 1, line.size(), f) == line.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed)
    return fail(Errc::io_error, fmt::format("{}: append failed: {}", path.string(), std::strerror(errno)));
  return {};
}

}  // namespace ramanbench::core::batch
