// The batch runner (see runner.hpp; docs/architecture.md, "The batch runner"). One thread runs
// the plan through three parts: BatchLaser (the laser's worker, driven synchronously), the
// AcquisitionStep (spectrometers, darks, one spectrum or series at the instruments) and the
// step writer with the RunRecord (files, journal, summary). Order per spectrum: every file
// renamed into place → journal record → summary row; files and journal reach the disk together
// by a group commit (syncfs). A kill at any moment leaves either a journaled step with complete
// files or one that a resume re-takes.
#include "ramanbench/core/batch/runner.hpp"

#include <fmt/format.h>

#include <optional>

#include "acquisition_step.hpp"
#include "batch_laser.hpp"
#include "run_record.hpp"
#include "step_writer.hpp"

namespace ramanbench::core::batch {
namespace {

using instruments::LaserState;
using Clock = std::chrono::steady_clock;

// Ends the run: the reason is what the operator reads; the step says where it happened.
struct Fault {
  std::string reason;
  bool stopped = false;  // a stop request rather than a failure
};

class Runner {
 public:
  Runner(Plan p, const RunOptions& o)
      : plan_(std::move(p)), opt_(o), laser_(plan_, opt_, [this](const std::string& l) { log(l); }) {}

  Result<RunReport> run() {
    if (auto l = laser_.open(); !l) return tl::unexpected(l.error());
    auto power_reader = open_power_meter();
    if (!power_reader) return tl::unexpected(power_reader.error());
    if (auto c = check_reachable(plan_, laser_.snapshot()->identity); !c) return tl::unexpected(c.error());
    steps_ = plan_steps(plan_);
    report_.planned = steps_.size();
    report_.warnings = plan_.warnings;
    for (const auto& w : plan_.warnings) log("warning: " + w);
    auto record = RunRecord::open(opt_.out_dir, opt_.resume, plan_, steps_, [this](const std::string& l) { log(l); });
    if (!record) return tl::unexpected(record.error());
    record_.emplace(std::move(*record));
    report_.resumed_done = record_->done().size();  // empty on a new run
    report_.summary_csv = opt_.out_dir / "summary.csv";
    record_->event("start", fmt::format("{} spectra planned, {} done", steps_.size(), record_->done().size()));

    AcquisitionStep acquisition(
        plan_, opt_, laser_, std::move(*power_reader), [this](const std::string& t) { progress(t); },
        [this](const std::string& l) { log(l); });
    std::optional<Fault> fault = take_steps(acquisition);

    // Laser off first, whatever happened; then what was written goes to disk.
    const auto off = laser_.off();
    if (auto fl = record_->sync(true, opt_.sync_interval); !fl && !fault) fault = Fault{fl.error().message, false};
    report_.laser_shutdown = laser_.shut_down(off);
    if (!off && !fault) fault = Fault{report_.laser_shutdown, false};
    finish(fault);
    return report_;
  }

 private:
  // The plan's power meter when the front end gave no reader (it follows the laser when simulated).
  Result<std::function<Result<double>()>> open_power_meter() {
    if (opt_.power_at_sample_mw || plan_.instruments.power_meter_uri.empty()) return opt_.power_at_sample_mw;
    instruments::PowerMeterOpenOptions po;
    po.laser = laser_.illumination();
    auto m = instruments::open_power_meter(plan_.instruments.power_meter_uri, po);
    if (!m)
      return fail(m.error().code,
                  fmt::format("power meter '{}': {}", plan_.instruments.power_meter_uri, m.error().message));
    std::shared_ptr<instruments::PowerMeter> meter = std::move(*m);
    laser_.follow_with(meter);
    return instruments::power_at_sample_reader(meter);
  }

  // Every step not done yet, in plan order, with the plan's pauses; the fault that ended them.
  std::optional<Fault> take_steps(AcquisitionStep& acquisition) {
    std::size_t last_sample = SIZE_MAX;
    for (const auto& step : steps_) {
      if (record_->done().count(step.index)) continue;
      if (opt_.stop.stop_requested()) return Fault{"stopped by request", true};
      const auto& a = plan_.acquisition;
      if (last_sample != SIZE_MAX && step.sample != last_sample && a.delay_between_samples.count() > 0)
        if (auto p = laser_.pause(a.delay_between_samples); !p) return Fault{p.error().message, true};
      if (last_sample == step.sample && step.repeat > 1 && a.delay_between_repeats.count() > 0)
        if (auto p = laser_.pause(a.delay_between_repeats); !p) return Fault{p.error().message, true};
      last_sample = step.sample;
      auto taken = acquisition.take(step);
      Result<void> written = taken ? Result<void>{} : tl::unexpected(taken.error());
      if (taken && taken->spectrum) {
        progress(taken->label + ": writing");
        written = write_step(plan_, opt_.out_dir, step, *taken->spectrum, taken->dark, taken->row);
      }
      if (!written) {
        // A stop request may surface as any device's own "cancelled" error: one reason for all.
        const bool stopped = written.error().code == Errc::cancelled || opt_.stop.stop_requested();
        return Fault{
            stopped ? std::string("stopped by request") : fmt::format("{}: {}", step.stem, written.error().message),
            stopped};
      }
      if (auto r = record_->record(taken->row, opt_.sync_interval); !r) return Fault{r.error().message, false};
      ++done_here_;
      progress(fmt::format("{} written", step.stem));
    }
    return std::nullopt;
  }

  void finish(const std::optional<Fault>& fault) {
    if (fault) {
      report_.outcome = fault->stopped ? RunOutcome::stopped : RunOutcome::failed;
      report_.reason = fault->reason;
      record_->event(fault->stopped ? "stopped" : "fault", fault->reason);
      log((fault->stopped ? "stopped: " : "fault: ") + fault->reason);
    } else {
      report_.outcome = RunOutcome::completed;
      if (auto w = record_->write_summary(); !w) {
        report_.outcome = RunOutcome::failed;
        report_.reason = w.error().message;
      } else {
        record_->event("completed", fmt::format("{} spectra", record_->done().size()));
      }
    }
    for (const auto& [i, r] : record_->done()) report_.spectra.push_back(r);
    progress(report_.outcome == RunOutcome::completed ? "completed" : report_.reason);
  }

  void log(const std::string& line) const {
    if (opt_.on_log) opt_.on_log(line);
  }

  void progress(const std::string& text) {
    // Progress is reported several times a spectrum: the natural place to renew the lease.
    laser_.renew();
    if (!opt_.on_progress) return;
    Progress p;
    p.done = record_ ? record_->done().size() : 0;
    p.total = steps_.size();
    p.step = text;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
    p.rate_per_s = elapsed > 0 && done_here_ > 0 ? static_cast<double>(done_here_) / elapsed : 0;
    p.eta_s = p.rate_per_s > 0 ? static_cast<double>(p.total - p.done) / p.rate_per_s : 0;
    if (laser_.open_now()) {
      const auto s = laser_.snapshot();
      p.laser_emitting = s->status.state == LaserState::emitting;
      p.laser_power_mw = s->status.actual_power_mw.value_or(0);
      p.laser_wavelength_nm = s->status.actual_wavelength_nm.value_or(0);
    }
    opt_.on_progress(p);
  }

  Plan plan_;
  const RunOptions& opt_;
  BatchLaser laser_;
  RunReport report_;
  std::vector<Step> steps_;
  std::optional<RunRecord> record_;
  std::size_t done_here_ = 0;
  Clock::time_point started_ = Clock::now();
};

}  // namespace

Result<RunReport> run_plan(const Plan& plan, const RunOptions& options) {
  Runner r(plan, options);
  return r.run();
}

}  // namespace ramanbench::core::batch
