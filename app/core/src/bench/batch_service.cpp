// The Batch panel's service over the plan runner: load_plan for loading and validation,
// run_plan on a std::jthread with progress, log lines and cancellation published to the
// board. A run whose results folder already holds its journal resumes it.
#include "ramanbench/core/bench/batch_service.hpp"

#include <fmt/core.h>
#include <mutex>
#include <thread>

#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::core::bench {
namespace {

class PlanRunnerService final : public BatchService {
 public:
  PlanRunnerService(StatusBoard& board, BatchContext context) : board_(board), context_(std::move(context)) {}
  ~PlanRunnerService() override {
    std::lock_guard lock(mutex_);
    if (run_.joinable()) run_.request_stop();  // the runner switches the laser off; run_ joins
  }

  void load(const std::string& plan_path) override {
    std::lock_guard lock(mutex_);
    if (running_) return refuse("load", "a plan is running");
    plan_.reset();
    path_ = plan_path;
    board_.update([&](StatusSnapshot& st) {
      st.batch = {};
      st.batch.plan_path = plan_path;
      board_.append_log(st, LogLevel::info, "batch: plan " + plan_path + " loaded (validate next)");
    });
  }

  void validate() override {
    std::lock_guard lock(mutex_);
    if (running_) return refuse("validate", "a plan is running");
    std::vector<spectra::ReferenceStandard> standards;
    if (auto s = spectra::load_reference_standards(context_.reference_standards_json)) standards = std::move(*s);
    auto plan = batch::load_plan(path_, standards);
    board_.update([&](StatusSnapshot& st) {
      auto& b = st.batch;
      b.validated = true;
      b.valid = plan.has_value();
      b.error.clear();
      if (!plan) {
        b.validation_message = plan.error().message;
        board_.append_log(st, LogLevel::warning, "batch: " + plan.error().message);
        return;
      }
      b.total_steps = static_cast<int>(batch::plan_steps(*plan).size());
      b.done_steps = 0;
      b.results_dir = results_dir(*plan).string();
      b.validation_message =
          fmt::format("valid: {} samples, {} spectra{}", plan->samples.size(), b.total_steps,
                      plan->warnings.empty() ? "" : fmt::format(" ({} warnings)", plan->warnings.size()));
      board_.append_log(st, LogLevel::info, "batch: " + path_ + ": " + b.validation_message);
      for (const auto& w : plan->warnings) board_.append_log(st, LogLevel::warning, "batch: " + w);
    });
    if (plan) plan_ = std::move(*plan);
  }

  void run() override {
    std::lock_guard lock(mutex_);
    if (running_) return refuse("run", "already running");
    if (!plan_) return refuse("run", "validate the plan first");
    if (run_.joinable()) run_.join();  // the previous run has finished (running_ is false)
    running_ = true;
    board_.update([&](StatusSnapshot& st) {
      st.batch.running = true;
      st.batch.error.clear();
      st.batch.current_step = "releasing the bench's instruments";
    });
    run_ = std::jthread([this, plan = *plan_](std::stop_token stop) { execute(plan, stop); });
  }

  void cancel() override {
    std::lock_guard lock(mutex_);
    if (run_.joinable()) run_.request_stop();
  }

 private:
  [[nodiscard]] std::filesystem::path results_dir(const batch::Plan& plan) const {
    return context_.results_root / std::filesystem::path(plan.source).stem();
  }

  void refuse(const char* what, const std::string& why) {
    board_.log(LogLevel::warning, fmt::format("batch {} refused: {}", what, why));
  }

  void execute(const batch::Plan& plan, std::stop_token stop) {
    auto finish = [&](LogLevel level, const std::string& text, const std::string& error) {
      board_.update([&](StatusSnapshot& st) {
        st.batch.running = false;
        st.batch.current_step = text;
        st.batch.error = error;
        board_.append_log(st, level, "batch: " + (error.empty() ? text : error));
      });
      std::lock_guard lock(mutex_);
      running_ = false;
    };
    if (context_.release_instruments) {
      if (auto e = context_.release_instruments(stop); !e.empty()) return finish(LogLevel::error, "not started", e);
    }
    batch::RunOptions o;
    o.out_dir = results_dir(plan);
    std::error_code ec;
    o.resume = std::filesystem::exists(o.out_dir / "journal.jsonl", ec);
    o.stop = stop;
    o.profile_dir = context_.profile_dir;
    o.software_version = k_software;
    o.on_log = [&](const std::string& line) { board_.log(LogLevel::info, "batch: " + line); };
    o.on_progress = [&](const batch::Progress& p) {
      board_.update([&](StatusSnapshot& st) {
        st.batch.done_steps = static_cast<int>(p.done);
        st.batch.total_steps = static_cast<int>(p.total);
        st.batch.current_step = p.step;
      });
    };
    board_.update([&](StatusSnapshot& st) {
      st.batch.results_dir = o.out_dir.string();
      board_.append_log(
          st, LogLevel::info,
          fmt::format("batch: {} {} -> {}", o.resume ? "resuming" : "running", plan.source, o.out_dir.string()));
    });
    auto report = batch::run_plan(plan, o);
    if (!report) return finish(LogLevel::error, "not started", report.error().message);
    const std::string laser = "laser " + report->laser_shutdown;
    switch (report->outcome) {
      case batch::RunOutcome::completed:
        return finish(LogLevel::info, fmt::format("done: {} spectra; {}", report->spectra.size(), laser), "");
      case batch::RunOutcome::stopped:
        return finish(LogLevel::info,
                      fmt::format("stopped after {} of {} spectra (Run resumes); {}", report->spectra.size(),
                                  report->planned, laser),
                      "");
      case batch::RunOutcome::failed:
        return finish(LogLevel::error, "failed",
                      fmt::format("{}; {} of {} spectra written (Run resumes); {}", report->reason,
                                  report->spectra.size(), report->planned, laser));
    }
  }

  StatusBoard& board_;
  BatchContext context_;
  std::mutex mutex_;
  std::string path_;
  std::optional<batch::Plan> plan_;
  bool running_ = false;
  std::jthread run_;  // last: joined first on destruction
};

}  // namespace

std::unique_ptr<BatchService> make_batch_service(StatusBoard& board, BatchContext context) {
  return std::make_unique<PlanRunnerService>(board, std::move(context));
}

}  // namespace ramanbench::core::bench
