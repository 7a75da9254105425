// The batch runner: connects the instruments, checks the plan against them, takes darks,
// sets wavelength and power, waits for the laser to settle, acquires, processes, writes each
// spectrum and journals it, so an interrupted run resumes where it stopped. The laser goes
// off at the end, on every error and on a stop request. It never needs a terminal: the CLI
// and the GUI (on a worker thread) both drive it through RunOptions.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "ramanbench/core/batch/plan.hpp"
#include "ramanbench/core/batch/summary.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::core::batch {

struct Progress {
  std::size_t done = 0;  // spectra written (including those a resume found done)
  std::size_t total = 0;
  std::string step;       // "PS-1 785.00 nm repeat 2/3: acquiring"
  double rate_per_s = 0;  // spectra per second in this process
  double eta_s = 0;       // remaining / rate; 0 when unknown
  // Laser as last seen (for front ends that show it).
  bool laser_emitting = false;
  double laser_power_mw = 0;
  double laser_wavelength_nm = 0;
};

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;                               // continue the run journaled in out_dir (same plan hash)
  std::function<void(const Progress&)> on_progress;  // called on the runner's thread
  std::function<void(const std::string&)> on_log;    // one line per event (warnings, faults)
  std::stop_token stop;                              // cancels within one exposure
  // Optional power meter at the sample: recorded as power_at_sample_mw in each spectrum's
  // metadata and summary.csv; regulates the laser when a sample sets target_power_at_sample_mw.
  std::function<Result<double>()> power_at_sample_mw;
  double regulation_tolerance_rel = 0.01;  // |meter - target| <= rel * target
  int regulation_max_steps = 12;
  // Simulated spectrometers only: exposures take no wall-clock time (benchmarks, tests).
  bool virtual_time = false;
  // Files and journal records reach the disk together (one syncfs) at most this long after
  // a spectrum; 0 flushes after every spectrum. A killed process loses nothing either way (the
  // kernel keeps what was written); a power cut loses at most this span, which --resume re-takes.
  std::chrono::milliseconds sync_interval{100};
  std::filesystem::path profile_dir;  // laser profiles
  std::string software_version;
};

enum class RunOutcome { completed, stopped, failed };

struct RunReport {
  RunOutcome outcome = RunOutcome::failed;
  std::string reason;  // why it stopped or failed ("" when completed)
  std::size_t planned = 0;
  std::size_t resumed_done = 0;       // steps a resume found already written
  std::vector<SummaryRow> spectra;    // every spectrum of the run, in plan order (done before + now)
  std::vector<std::string> warnings;  // plan warnings (e.g. nearest reachable wavelength)
  std::string laser_shutdown;         // how the laser was left ("emission off (verified)")
  std::filesystem::path summary_csv;
};

// Errors (Result) only for what prevents a run from starting: unreadable plan out dir,
// a journal of another plan, unreachable wavelengths, instruments that do not connect. A
// fault during the run returns a report with outcome failed and the reason; files already
// written stay, and `resume` continues.
Result<RunReport> run_plan(const Plan& plan, const RunOptions& options);

}  // namespace ramanbench::core::batch
