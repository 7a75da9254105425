// `ramanbench acquire --plan PLAN.toml --out DIR [--resume]`: headless batch acquisition.
// The plan is checked before anything moves; then the core runner takes every spectrum,
// with a progress bar on a terminal and one log line per event otherwise. SIGINT/SIGTERM
// stop the run through its normal path (laser off, journal closed); --resume continues it.
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fmt/core.h>
#include <memory>
#include <stop_token>
#include <thread>

#include "cli/commands.hpp"
#include "cli/paths.hpp"
#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/core/signal_guard.hpp"
#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::cli {
namespace {

struct AcquireArgs {
  std::string plan;
  std::string out;
  bool resume = false;
  bool check_only = false;
};

std::string duration_text(double s) {
  if (s <= 0) return "--";
  const auto t = static_cast<long long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

int run_acquire(const AcquireArgs& a) {
  auto standards = spectra::load_reference_standards(assets_dir() / "calibration" / "reference_standards.json");
  if (!standards) return report_error("acquire", standards.error().message);
  auto plan = core::batch::load_plan(a.plan, *standards);
  if (!plan) return report_error("acquire", plan.error().message);
  if (a.check_only) {
    fmt::print("{}: {} samples, {} spectra planned; plan hash {:016x}\n", a.plan, plan->samples.size(),
               core::batch::plan_steps(*plan).size(), plan->hash);
    for (const auto& w : plan->warnings) fmt::print("warning: {}\n", w);
    return 0;
  }

  const bool tty = ::isatty(STDOUT_FILENO) == 1;
  core::SignalGuard guard;
  std::stop_source stop;
  std::atomic<bool> finished{false};
  // SignalGuard only raises a flag; this turns it into the runner's stop request.
  std::thread watcher([&] {
    while (!finished.load()) {
      if (core::SignalGuard::stop_requested()) {
        stop.request_stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  core::batch::RunOptions o;
  o.out_dir = a.out;
  o.resume = a.resume;
  o.stop = stop.get_token();
  o.profile_dir = assets_dir() / "devices";
  o.software_version = k_software;
  std::size_t last_done = SIZE_MAX;
  o.on_log = [&](const std::string& line) {
    if (tty) fmt::print("\r\033[K");
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  o.on_progress = [&](const core::batch::Progress& p) {
    if (tty) {
      const int width = 30;
      const int filled = p.total ? static_cast<int>(static_cast<double>(width) * static_cast<double>(p.done) /
                                                    static_cast<double>(p.total))
                                 : 0;
      fmt::print("\r\033[K[{}{}] {}/{} {:.1f}/s ETA {}  {}", std::string(static_cast<std::size_t>(filled), '#'),
                 std::string(static_cast<std::size_t>(width - filled), '.'), p.done, p.total, p.rate_per_s,
                 duration_text(p.eta_s), p.step.substr(0, 60));
      std::fflush(stdout);
    } else if (p.done != last_done) {
      // Plain lines only when a spectrum is written, so a log file stays readable.
      fmt::print("[{}/{}] {} ({:.1f}/s, ETA {})\n", p.done, p.total, p.step, p.rate_per_s, duration_text(p.eta_s));
      std::fflush(stdout);
    }
    last_done = p.done;
  };
  auto report = core::batch::run_plan(*plan, o);
  finished = true;
  watcher.join();
  if (tty) fmt::print("\n");
  if (!report) return report_error("acquire", report.error().message);
  const auto done = report->spectra.size();
  if (report->outcome == core::batch::RunOutcome::completed) {
    fmt::print("completed: {} spectra in {} ({} resumed); summary {}; laser {}\n", done, a.out, report->resumed_done,
               report->summary_csv.string(), report->laser_shutdown);
    return 0;
  }
  if (core::SignalGuard::signal_number() != 0)
    report->reason = fmt::format("{} (signal {})", report->reason, core::SignalGuard::signal_number());
  fmt::print("laser: {}\n", report->laser_shutdown);
  std::fflush(stdout);
  return report_error("acquire", fmt::format("{}; {} of {} spectra written; continue with --resume", report->reason,
                                             done, report->planned));
}

}  // namespace

void add_acquire_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<AcquireArgs>();
  CLI::App* cmd = root.add_subcommand(
      "acquire", "Headless batch acquisition from a plan (samples x excitations x repeats); --resume continues a run");
  cmd->add_option("--plan", args->plan, "Plan file (TOML; keys in assets/plans/README.md)")->required();
  cmd->add_option("--out", args->out, "Output folder (spectra, summary.csv, journal.jsonl)");
  cmd->add_flag("--resume", args->resume, "Continue the run journaled in --out (same plan)");
  cmd->add_flag("--check", args->check_only, "Only check the plan (no instrument is opened)");
  cmd->callback([args, &run] {
    run = [args] {
      if (!args->check_only && args->out.empty()) {
        std::fprintf(stderr, "ramanbench acquire: error: --out DIR is required (try 'ramanbench acquire --help')\n");
        return 2;
      }
      return run_acquire(*args);
    };
  });
}

}  // namespace ramanbench::cli
