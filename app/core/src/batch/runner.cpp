// The batch runner (see runner.hpp). One thread runs the plan; the laser has its worker
// (LaserWorker: polling, heartbeats, the safety policy), the spectrometers are owned by the
// runner. Order per spectrum: every file renamed into place → journal record → summary row;
// files and journal reach the disk together by a group commit (syncfs). A kill at any moment
// leaves either a journaled step with complete files or one that a resume re-takes.
#include "ramanbench/core/batch/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "ramanbench/core/batch/journal.hpp"
#include "ramanbench/core/chart.hpp"
#include "ramanbench/core/laser_session.hpp"
#include "ramanbench/core/laser_worker.hpp"
#include "ramanbench/core/processing_outputs.hpp"
#include "ramanbench/core/series/run_series.hpp"
#include "ramanbench/instruments/laser_factory.hpp"
#include "ramanbench/instruments/power_meter.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/json_format.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "step_files.hpp"

namespace ramanbench::core::batch {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using instruments::LaserState;
using Clock = std::chrono::steady_clock;

// Ends the run: the reason is what the operator reads; the step says where it happened.
struct Fault {
  std::string reason;
  bool stopped = false;  // a stop request rather than a failure
};

std::string emission_fault(const LaserSnapshot& s) {
  std::string why = s.shutdown_reason.empty() ? s.last_error : s.shutdown_reason;
  if (s.status.fault_bits != 0) why += fmt::format(" (faults: {})", instruments::describe_faults(s.status.fault_bits));
  if (s.status.interlock_closed && !*s.status.interlock_closed && why.find("interlock") == std::string::npos)
    why += " (interlock open)";
  return why.empty() ? std::string(to_string(s.status.state)) : why;
}

struct Runner {
  Plan plan;
  const RunOptions& opt;
  RunReport report;
  std::vector<Step> steps;
  std::unique_ptr<LaserWorker> worker;
  std::unique_ptr<LaserSession> laser;
  std::map<std::string, std::unique_ptr<instruments::Spectrometer>> spectrometers;
  // Power at the sample: the front end's reader, else the plan's power meter (which follows
  // the laser when simulated).
  std::shared_ptr<instruments::PowerMeter> meter;
  std::function<Result<double>()> power_reader;
  std::map<std::string, std::vector<double>> darks;  // by spectrometer + integration + accumulations
  std::unique_ptr<Journal> journal;
  std::map<std::size_t, SummaryRow> done;
  // Laser state the runner asked for.
  bool emitting = false;
  double set_wavelength_nm = 0, set_power_mw = 0;
  bool warmed_up = false;
  std::size_t done_here = 0;
  Clock::time_point started = Clock::now();
  Clock::time_point last_sync = Clock::now();
  std::string step_text;

  Runner(Plan p, const RunOptions& o) : plan(std::move(p)), opt(o), power_reader(o.power_at_sample_mw) {}

  // What the simulated instruments see of the laser: its worker's latest snapshot.
  instruments::LaserIlluminationFn illumination() const {
    LaserWorker* w = worker.get();
    return [w] {
      const auto s = w->snapshot();
      instruments::LaserIllumination ill;
      ill.emitting = s->status.state == LaserState::emitting;
      ill.power_mw = s->status.actual_power_mw.value_or(0);
      ill.wavelength_nm = s->status.actual_wavelength_nm.value_or(0);
      return ill;
    };
  }

  Result<void> open_power_meter() {
    if (power_reader || plan.instruments.power_meter_uri.empty()) return {};
    instruments::PowerMeterOpenOptions po;
    po.laser = illumination();
    auto m = instruments::open_power_meter(plan.instruments.power_meter_uri, po);
    if (!m)
      return fail(m.error().code,
                  fmt::format("power meter '{}': {}", plan.instruments.power_meter_uri, m.error().message));
    meter = std::move(*m);
    power_reader = instruments::power_at_sample_reader(meter);
    return {};
  }

  void log(const std::string& line) const {
    if (opt.on_log) opt.on_log(line);
  }

  void progress(const std::string& text) {
    step_text = text;
    // Progress is reported several times a spectrum: the natural place to renew the lease.
    if (laser) laser->renew();
    if (!opt.on_progress) return;
    Progress p;
    p.done = done.size();
    p.total = steps.size();
    p.step = text;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    p.rate_per_s = elapsed > 0 && done_here > 0 ? static_cast<double>(done_here) / elapsed : 0;
    p.eta_s = p.rate_per_s > 0 ? static_cast<double>(p.total - p.done) / p.rate_per_s : 0;
    if (laser) {
      const auto s = laser->snapshot();
      p.laser_emitting = s->status.state == LaserState::emitting;
      p.laser_power_mw = s->status.actual_power_mw.value_or(0);
      p.laser_wavelength_nm = s->status.actual_wavelength_nm.value_or(0);
    }
    opt.on_progress(p);
  }

  Result<void> stop_check() const {
    if (opt.stop.stop_requested()) return fail(Errc::cancelled, "stopped by request");
    return {};
  }

  // ---- start-up: everything that can fail before the laser emits ----

  Result<void> open_laser() {
    instruments::LaserOpenOptions lo;
    lo.profile_dir = opt.profile_dir;
    auto l = instruments::open_laser(plan.instruments.laser_uri, lo);
    if (!l) return fail(l.error().code, fmt::format("laser '{}': {}", plan.instruments.laser_uri, l.error().message));
    LaserWorkerOptions wo;
    // Each spectrum waits for a status read after its exposure, so the poll period bounds
    // the rate at short integration times.
    wo.poll_period = std::chrono::milliseconds(2);
    // The lease must outlive the longest gap between renewals: one spectrum's exposures plus
    // its processing and writing (renewed around each acquisition and at each progress step).
    double longest_ms = 0;
    for (const auto& s : plan.samples)
      longest_ms = std::max(longest_ms, s.integration_ms.value_or(plan.acquisition.integration_ms) *
                                            s.accumulations.value_or(plan.acquisition.accumulations));
    longest_ms = std::max(longest_ms, plan.acquisition.integration_ms * std::max(1, plan.acquisition.dark_frames));
    wo.lease = std::chrono::milliseconds(2000 + static_cast<long long>(2 * longest_ms));
    worker = std::make_unique<LaserWorker>(std::move(*l), instruments::SteadyClock::instance(), wo);
    if (auto s = worker->start(); !s)
      return fail(s.error().code, fmt::format("laser '{}': {}", plan.instruments.laser_uri, s.error().message));
    laser = std::make_unique<LaserSession>(*worker, opt.stop);
    return {};
  }

  Result<instruments::Spectrometer*> spectrometer(const std::string& uri) {
    if (auto it = spectrometers.find(uri); it != spectrometers.end()) return it->second.get();
    instruments::SpectrometerOpenOptions so;
    so.virtual_time = opt.virtual_time;
    so.laser = illumination();
    auto d = instruments::open_spectrometer(uri, so);
    if (!d) return fail(d.error().code, fmt::format("spectrometer '{}': {}", uri, d.error().message));
    auto* raw = d->get();
    spectrometers.emplace(uri, std::move(*d));
    return raw;
  }

  Result<void> prepare_out_dir() {
    std::error_code ec;
    fs::create_directories(opt.out_dir, ec);
    if (ec || !fs::is_directory(opt.out_dir))
      return fail(Errc::io_error, fmt::format("{}: cannot create the output folder: {}", opt.out_dir.string(),
                                              ec ? ec.message() : "not a folder"));
    const auto jpath = opt.out_dir / "journal.jsonl";
    if (!opt.resume) {
      if (fs::exists(jpath, ec))
        return fail(Errc::invalid_argument,
                    fmt::format("{}: already holds a run (journal.jsonl); use --resume or another --out",
                                opt.out_dir.string()));
      auto j = Journal::create(jpath, plan.hash, steps.size(), plan.name);
      if (!j) return tl::unexpected(j.error());
      journal = std::move(*j);
      return write_summary();
    }
    auto st = read_journal(jpath);
    if (!st) {
      if (st.error().code == Errc::not_found)
        return fail(Errc::not_found, fmt::format("{}: nothing to resume (no journal.jsonl)", opt.out_dir.string()));
      return tl::unexpected(st.error());
    }
    if (st->plan_hash != plan.hash || st->total_steps != steps.size())
      return fail(
          Errc::invalid_argument,
          fmt::format(
              "{}: the journal belongs to another plan (hash {:016x}, {} spectra; this plan {:016x}, {} spectra)",
              opt.out_dir.string(), st->plan_hash, st->total_steps, plan.hash, steps.size()));
    for (const auto& t : leftover_temp_files(opt.out_dir)) {
      fs::remove(t, ec);
      log(fmt::format("removed the unfinished file {}", t.filename().string()));
    }
    for (auto& [i, row] : st->done) {
      if (i >= steps.size() || row.file != steps[i].stem) continue;
      bool complete = !row.files.empty();
      for (const auto& f : row.files)
        complete = complete && fs::is_regular_file(opt.out_dir / f, ec) && fs::file_size(opt.out_dir / f, ec) > 0;
      if (complete) {
        done.emplace(i, std::move(row));
      } else {
        log(fmt::format("{}: files incomplete, taking it again", steps[i].stem));
      }
    }
    report.resumed_done = done.size();
    auto j = Journal::append_to(jpath);
    if (!j) return tl::unexpected(j.error());
    journal = std::move(*j);
    (void)journal->record_event("resume", fmt::format("{} of {} spectra done", done.size(), steps.size()));
    return write_summary();
  }

  Result<void> write_summary() {
    std::vector<SummaryRow> rows;
    rows.reserve(done.size());
    for (const auto& [i, r] : done) rows.push_back(r);
    return write_file_atomic(opt.out_dir / "summary.csv", format_summary(rows));
  }

  // ---- laser ----

  Result<void> laser_off() {
    if (!emitting) return {};
    emitting = false;
    return laser->command(LaserCommandKind::disable_emission);
  }

  Result<void> check_emitting() {
    const auto s = laser->snapshot();
    if (!s->emission_requested || s->status.state == LaserState::fault || !s->connected)
      return fail(Errc::safety, fmt::format("laser stopped emitting: {}", emission_fault(*s)));
    return {};
  }

  Result<void> settle(double wavelength_nm, double power_mw) {
    const auto& a = plan.acquisition;
    auto ok = laser->wait_for(
        [&](const LaserSnapshot& s) {
          if (!s.emission_requested || s.status.state == LaserState::fault) return true;  // reported below
          if (s.status.state != LaserState::emitting) return false;
          const bool wl = !s.status.actual_wavelength_nm ||
                          std::abs(*s.status.actual_wavelength_nm - wavelength_nm) <= a.wavelength_tolerance_nm;
          const bool pw = !s.status.actual_power_mw ||
                          std::abs(*s.status.actual_power_mw - power_mw) <= a.power_tolerance_rel * power_mw + 1e-6;
          return wl && pw;
        },
        a.settle_timeout, fmt::format("settle at {:.3f} nm, {:.2f} mW", wavelength_nm, power_mw));
    if (!ok) return ok;
    return check_emitting();
  }

  // Wavelength and power as the step needs them, emission on and settled.
  Result<bool> set_laser(double wavelength_nm, double power_mw) {
    bool changed = false;
    if (std::abs(wavelength_nm - set_wavelength_nm) > 1e-9) {
      if (auto r = laser->command(LaserCommandKind::set_wavelength_nm, wavelength_nm); !r)
        return fail(r.error().code, fmt::format("set wavelength {:.3f} nm: {}", wavelength_nm, r.error().message));
      // The meter's calibration factor follows the wavelength (optical profile).
      if (meter && meter->profile() == instruments::PowerMeterProfile::optical)
        if (auto r = meter->set_wavelength_nm(wavelength_nm); !r)
          return fail(r.error().code, fmt::format("power meter at {:.3f} nm: {}", wavelength_nm, r.error().message));
      set_wavelength_nm = wavelength_nm;
      changed = true;
    }
    if (std::abs(power_mw - set_power_mw) > 1e-9) {
      if (auto r = laser->command(LaserCommandKind::set_power_mw, power_mw); !r)
        return fail(r.error().code, fmt::format("set power {:.3f} mW: {}", power_mw, r.error().message));
      set_power_mw = power_mw;
      changed = true;
    }
    if (!emitting) {
      (void)laser->command(LaserCommandKind::arm);
      auto armed = laser->wait_for(
          [](const LaserSnapshot& s) {
            return s.status.state == LaserState::armed || s.status.state == LaserState::emitting ||
                   s.status.state == LaserState::warmup;
          },
          plan.acquisition.settle_timeout, "arm");
      if (!armed) {
        const auto s = laser->snapshot();
        return fail(armed.error().code, fmt::format("{} (state {}: {})", armed.error().message,
                                                    to_string(s->status.state), emission_fault(*s)));
      }
      if (auto r = laser->command(LaserCommandKind::enable_emission); !r)
        return fail(r.error().code, fmt::format("emission on: {}", r.error().message));
      emitting = true;
      changed = true;
    }
    if (changed) {
      if (auto s = settle(set_wavelength_nm, set_power_mw); !s) return tl::unexpected(s.error());
    }
    if (!warmed_up && plan.acquisition.laser_warmup.count() > 0) {
      log(fmt::format("laser warm-up {} ms", plan.acquisition.laser_warmup.count()));
      if (auto p = laser->pause(plan.acquisition.laser_warmup); !p) return tl::unexpected(p.error());
      if (auto c = check_emitting(); !c) return tl::unexpected(c.error());
    }
    warmed_up = true;
    return changed;
  }

  // Proportional regulation of the set-point until the meter reads the target.
  Result<void> regulate(const Sample& s, double wavelength_nm) {
    if (!s.target_power_at_sample_mw || !power_reader) return {};
    const double target = *s.target_power_at_sample_mw;
    const double max_mw = laser->snapshot()->identity.max_power_mw;
    for (int i = 0; i < opt.regulation_max_steps; ++i) {
      auto m = power_reader();
      if (!m) return fail(m.error().code, fmt::format("power meter: {}", m.error().message));
      if (std::abs(*m - target) <= opt.regulation_tolerance_rel * target) return {};
      if (!(*m > 0))
        return fail(
            Errc::device,
            fmt::format("power meter reads {} mW at a {:.3f} mW set-point: no light at the sample", *m, set_power_mw));
      double next = set_power_mw * target / *m;
      if (max_mw > 0) next = std::min(next, max_mw);
      if (std::abs(next - set_power_mw) < 1e-6)
        return fail(Errc::device,
                    fmt::format("cannot reach {:.3f} mW at the sample: {:.3f} mW at the laser's maximum {:.1f} mW",
                                target, *m, max_mw));
      auto r = set_laser(wavelength_nm, next);
      if (!r) return tl::unexpected(r.error());
    }
    auto m = power_reader();
    if (m && std::abs(*m - target) <= opt.regulation_tolerance_rel * target) return {};
    return fail(Errc::numerical,
                fmt::format("power at the sample did not reach {:.3f} mW within {} steps (last {:.3f} mW)", target,
                            opt.regulation_max_steps, m ? *m : 0.0));
  }

  // ---- spectrometer ----

  Result<instruments::SpectrumFrame> acquire(instruments::Spectrometer& dev, const std::string& uri) {
    laser->renew();
    auto f = dev.acquire({plan.acquisition.electric_dark, plan.acquisition.nonlinearity}, opt.stop);
    laser->renew();
    if (f) return f;
    if (f.error().code == Errc::cancelled || opt.stop.stop_requested()) return f;
    // One reconnect (an unplug and replug, or a glitch); a second failure ends the run.
    log(fmt::format("spectrometer '{}': {}; reconnecting", uri, f.error().message));
    if (auto r = dev.reconnect(); !r)
      return fail(Errc::device, fmt::format("spectrometer '{}' lost ({}); reconnect failed: {}", uri, f.error().message,
                                            r.error().message));
    auto again = dev.acquire({plan.acquisition.electric_dark, plan.acquisition.nonlinearity}, opt.stop);
    if (!again) return fail(Errc::device, fmt::format("spectrometer '{}': {}", uri, again.error().message));
    return again;
  }

  Result<void> configure(instruments::Spectrometer& dev, double integration_ms, int accumulations) {
    const auto us = std::chrono::microseconds(static_cast<long long>(std::llround(integration_ms * 1000)));
    if (dev.integration() != us)
      if (auto r = dev.set_integration(us); !r)
        return fail(r.error().code, fmt::format("integration_ms {}: {}", integration_ms, r.error().message));
    if (dev.averaging() != accumulations)
      if (auto r = dev.set_averaging(accumulations); !r)
        return fail(r.error().code, fmt::format("accumulations {}: {}", accumulations, r.error().message));
    return {};
  }

  Result<const std::vector<double>*> dark_for(instruments::Spectrometer& dev, const std::string& uri,
                                              double integration_ms, int accumulations) {
    const auto key = fmt::format("{}|{}|{}", uri, integration_ms, accumulations);
    if (auto it = darks.find(key); it != darks.end()) return &it->second;
    // Darks need the laser off; it comes back on (and settles) for the next spectrum.
    if (auto r = laser_off(); !r)
      return fail(r.error().code, fmt::format("emission off for darks: {}", r.error().message));
    if (auto w = laser->wait_for(
            [](const LaserSnapshot& s) {
              return s.status.state != LaserState::emitting && s.status.state != LaserState::warmup;
            },
            10s, "stop emitting");
        !w)
      return tl::unexpected(w.error());
    progress(fmt::format("dark frames ({} x {} ms)", plan.acquisition.dark_frames, integration_ms));
    std::vector<double> sum;
    for (int i = 0; i < plan.acquisition.dark_frames; ++i) {
      auto f = acquire(dev, uri);
      if (!f) return tl::unexpected(f.error());
      if (sum.empty()) sum.assign(f->counts.size(), 0.0);
      for (std::size_t k = 0; k < sum.size() && k < f->counts.size(); ++k) sum[k] += f->counts[k];
      laser->renew();
    }
    for (auto& v : sum) v /= plan.acquisition.dark_frames;
    return &darks.emplace(key, std::move(sum)).first->second;
  }

  // ---- one spectrum ----

  Result<SummaryRow> take(const Step& step) {
    const auto& s = plan.samples[step.sample];
    const auto& ex = s.excitations[step.excitation];
    const auto& uri = spectrometer_for(plan, step);
    const double integration_ms = s.integration_ms.value_or(plan.acquisition.integration_ms);
    const int accumulations = s.accumulations.value_or(plan.acquisition.accumulations);
    const auto label = fmt::format("{} {:.2f} nm repeat {}/{}", s.name, ex.wavelength_nm, step.repeat, s.repeats);

    auto dev = spectrometer(uri);
    if (!dev) return tl::unexpected(dev.error());
    if (auto c = configure(**dev, integration_ms, accumulations); !c) return tl::unexpected(c.error());
    const std::vector<double>* dark = nullptr;
    if (plan.acquisition.dark_frames > 0) {
      auto d = dark_for(**dev, uri, integration_ms, accumulations);
      if (!d) return tl::unexpected(d.error());
      dark = *d;
    }
    progress(label + ": laser");
    const double power = set_power_mw > 0 && s.target_power_at_sample_mw && power_reader &&
                                 std::abs(set_wavelength_nm - ex.wavelength_nm) < 1e-9
                             ? set_power_mw  // keep the regulated set-point between repeats
                             : ex.power_mw;
    auto changed = set_laser(ex.wavelength_nm, power);
    if (!changed) return tl::unexpected(changed.error());
    if (*changed) {
      if (auto r = regulate(s, ex.wavelength_nm); !r) return tl::unexpected(r.error());
      for (int i = 0; i < plan.acquisition.throwaway_frames; ++i) {
        auto f = acquire(**dev, uri);
        if (!f) return tl::unexpected(f.error());
      }
    }
    std::optional<double> at_sample;
    if (power_reader) {
      auto m = power_reader();
      if (!m) return fail(m.error().code, fmt::format("power meter: {}", m.error().message));
      at_sample = *m;
    }
    if (s.series_frames) return take_series(step, **dev, uri, integration_ms, at_sample);
    progress(label + ": acquiring");
    const auto before = laser->snapshot();
    auto frame = acquire(**dev, uri);
    if (!frame) return tl::unexpected(frame.error());
    // A spectrum is only good if the laser emitted throughout its exposure: it counts once a
    // status read after the exposure ended still shows EMITTING (at most one poll period).
    const auto exposure_end = Clock::now();
    if (auto w =
            laser->wait_for([&](const LaserSnapshot& sn) { return sn.status.read_at >= exposure_end || !sn.connected; },
                            5s, "report its status after the exposure");
        !w)
      return tl::unexpected(w.error());
    if (auto c = check_emitting(); !c) return tl::unexpected(c.error());
    const auto after = laser->snapshot();
    if (after->status.state != LaserState::emitting)
      return fail(Errc::safety, fmt::format("laser left EMITTING during the exposure ({})", emission_fault(*after)));

    if (frame->saturated_pixels > 0)
      log(fmt::format("warning: {}: {} saturated pixels (lower power_mw or integration_ms)", step.stem,
                      frame->saturated_pixels));
    auto spectrum = instruments::to_spectrum(**dev, *frame, s.name);
    auto& m = spectrum.meta;
    m.title = fmt::format("{} {} {:.2f} nm repeat {}", plan.name, s.name, ex.wavelength_nm, step.repeat);
    m.excitation_nm = after->status.actual_wavelength_nm.value_or(ex.wavelength_nm);
    m.laser_power_mw = after->status.actual_power_mw.value_or(set_power_mw);
    m.software_version = opt.software_version;
    m.extra["plan"] = plan.name;
    m.extra["plan_hash"] = fmt::format("{:016x}", plan.hash);
    m.extra["step"] = std::to_string(step.index);
    m.extra["repeat"] = std::to_string(step.repeat);
    m.extra["laser"] = before->identity.model + " (" + plan.instruments.laser_uri + ")";
    m.extra["laser_setpoint_mw"] = spectra::format_double(set_power_mw);
    m.extra["excitation_setpoint_nm"] = spectra::format_double(ex.wavelength_nm);
    m.extra["spectrometer_uri"] = uri;
    if (ex.calibrated) {
      m.extra["excitation_source"] = "calibrated lambda_opt";
      m.extra["lambda_opt_nm"] = spectra::format_double(ex.requested_nm);
      if (ex.lambda_sigma_nm) m.extra["lambda_opt_sigma_nm"] = spectra::format_double(*ex.lambda_sigma_nm);
      if (!ex.note.empty()) m.extra["excitation_note"] = ex.note;
    }
    if (at_sample) m.extra["power_at_sample_mw"] = spectra::format_double(*at_sample);
    if (auto t = (*dev)->detector_temperature_c()) m.detector_temperature_c = *t;

    SummaryRow row =
        summary_row(step, integration_ms, accumulations, at_sample, m.instrument_model + " " + m.instrument_serial);
    row.timestamp_utc = m.timestamp_utc;

    progress(label + ": writing");
    StepFiles files(opt.out_dir);
    if (auto w = write(step, spectrum, dark, files, row); !w) return tl::unexpected(w.error());
    row.files = files.names();
    return row;
  }

  // Series mode: the laser is set and settled; the recorder streams every exposure to one file.
  Result<SummaryRow> take_series(const Step& step, instruments::Spectrometer& dev, const std::string& uri,
                                 double integration_ms, std::optional<double> at_sample) {
    const auto& s = plan.samples[step.sample];
    const auto& ex = s.excitations[step.excitation];
    const std::string name = step.stem + (s.series_format == "csv" ? ".series.csv" : ".h5");
    const fs::path path = opt.out_dir / name;
    // A series a crash cut short is continued after its last complete frame on --resume; a
    // file that cannot be continued stops the run with the reason (series_writer.hpp).
    series::SeriesOptions so;
    so.writer.resume = opt.resume;
    if (!opt.resume) {
      std::error_code ec;
      fs::remove(path, ec);
    }
    progress(fmt::format("{} {:.2f} nm repeat {}/{}: series of {}", s.name, ex.wavelength_nm, step.repeat, s.repeats,
                         *s.series_frames));
    so.frames = static_cast<std::uint64_t>(*s.series_frames);
    so.integration = std::chrono::microseconds(static_cast<long long>(std::llround(integration_ms * 1000)));
    so.out = path;
    const auto before = laser->snapshot();
    so.excitation_nm = before->status.actual_wavelength_nm.value_or(ex.wavelength_nm);
    so.power_mw = before->status.actual_power_mw.value_or(set_power_mw);
    // A series outlasts the laser's application lease: renew it every frame, and end the
    // series as soon as the laser stops emitting (interlock, fault, lost link).
    so.on_frame = [this]() -> Result<void> {
      laser->renew();
      return check_emitting();
    };
    auto rep = series::run_series(dev, so, opt.stop);
    if (!rep) return fail(rep.error().code, fmt::format("{}: {}", step.stem, rep.error().message));
    if (rep->continued)
      log(fmt::format(
          "{}: continued {} after its {} complete frames{}", step.stem, name, rep->continued->frames,
          rep->continued->rows_cut ? fmt::format(" ({} incomplete rows cut)", rep->continued->rows_cut) : ""));
    if (auto c = check_emitting(); !c) return tl::unexpected(c.error());
    if (rep->stats.overflowed())
      log(fmt::format("warning: {}: series dropped {} of {} frames (ring overflow)", step.stem,
                      rep->stats.frames_dropped, rep->stats.frames_acquired));
    log(fmt::format("{}: {} frames in {:.2f} s -> {}", step.stem,
                    rep->stats.frames_written + (rep->continued ? rep->continued->frames : 0),
                    std::chrono::duration<double>(rep->elapsed).count(), name));
    SummaryRow row = summary_row(step, integration_ms, 1, at_sample,
                                 dev.identity().model + " " + dev.identity().serial + " (" + uri + ")");
    row.files = {name};
    return row;
  }

  // The summary row of a step, built in this one place for single spectra and series.
  SummaryRow summary_row(const Step& step, double integration_ms, int accumulations, std::optional<double> at_sample,
                         std::string spectrometer) const {
    const auto& s = plan.samples[step.sample];
    SummaryRow row;
    row.step = step.index;
    row.sample = s.name;
    row.excitation_nm = s.excitations[step.excitation].wavelength_nm;
    row.repeat = step.repeat;
    row.file = step.stem;
    row.integration_ms = integration_ms;
    row.accumulations = accumulations;
    row.power_mw = set_power_mw;
    row.power_at_sample_mw = at_sample;
    row.spectrometer = std::move(spectrometer);
    return row;
  }

  Result<void> write(const Step& step, spectra::Spectrum& spectrum, const std::vector<double>* dark, StepFiles& files,
                     SummaryRow& row) {
    const auto& o = plan.output;
    if (!o.process) {
      if (dark && dark->size() == spectrum.y.size()) {
        for (std::size_t i = 0; i < spectrum.y.size(); ++i) spectrum.y[i] -= (*dark)[i];
        spectrum.meta.processing.push_back(fmt::format("dark subtracted ({} frames)", plan.acquisition.dark_frames));
      }
      if (o.csv)
        if (auto w = files.put(step.stem + ".csv", spectra::format_csv(spectrum)); !w) return w;
      if (o.jcamp)
        if (auto w = files.put(step.stem + ".jdx", spectra::format_jcamp(spectrum)); !w) return w;
      if (o.json) {
        const auto j = spectra::to_json(spectrum, spectra::JsonContent::metadata_only);
        if (auto w =
                files.put(step.stem + ".json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
            !w)
          return w;
      }
      if (o.png) {
        Chart c;
        c.title = spectrum.meta.title;
        c.x_label = "wavelength (nm)";
        c.y_label = "intensity (counts)";
        c.series.push_back({"counts", spectrum.x, spectrum.y, k_palette[0], 1, false});
        if (auto w = write_chart_png(opt.out_dir / (step.stem + ".png"), c); !w) return w;
        files.adopt(step.stem + ".png");
      }
      return {};
    }
    // Processing on: peaks in Raman shift, which needs the excitation.
    auto shifted = spectra::convert_x(spectrum, spectra::XUnit::raman_shift_cm1);
    if (!shifted) return fail(shifted.error().code, fmt::format("{}: {}", step.stem, shifted.error().message));
    spectra::PipelineConfig cfg = plan.processing;
    if (dark && dark->size() == shifted->y.size()) cfg.dark = *dark;
    auto timed = run_timed(*shifted, cfg);
    if (!timed) return fail(timed.error().code, fmt::format("{}: processing: {}", step.stem, timed.error().message));
    const auto& r = timed->result;
    row.baseline_converged = r.baseline_info.converged;
    const spectra::PeakRow* best = nullptr;
    for (const auto& p : r.peaks)
      if (!best || p.height > best->height) best = &p;
    if (best) {
      row.peak_position = best->fit ? best->fit->center.value : best->position;
      row.peak_height = best->height;
      row.peak_snr = best->snr;
    }
    if (o.csv)
      if (auto w = files.put(step.stem + ".csv", format_processing_csv(r, r.output.x_unit)); !w) return w;
    if (o.peaks_csv)
      if (auto w = files.put(step.stem + ".peaks.csv", format_peaks_csv(r)); !w) return w;
    if (o.jcamp)
      if (auto w = files.put(step.stem + ".jdx", spectra::format_jcamp(r.output)); !w) return w;
    if (o.json) {
      const auto j = processing_json(r, cfg, timed->timings, timed->total_ms);
      if (auto w =
              files.put(step.stem + ".json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
          !w)
        return w;
    }
    if (o.png) {
      if (auto w = write_processing_png(opt.out_dir / (step.stem + ".png"), r, r.output.x_unit, spectrum.meta.title);
          !w)
        return w;
      files.adopt(step.stem + ".png");
    }
    return {};
  }

  // ---- the run ----

  Result<RunReport> run() {
    report.planned = 0;
    if (auto l = open_laser(); !l) return tl::unexpected(l.error());
    if (auto m = open_power_meter(); !m) return tl::unexpected(m.error());
    if (auto c = check_reachable(plan, worker->snapshot()->identity); !c) return tl::unexpected(c.error());
    steps = plan_steps(plan);
    report.planned = steps.size();
    report.warnings = plan.warnings;
    for (const auto& w : plan.warnings) log("warning: " + w);
    if (auto d = prepare_out_dir(); !d) return tl::unexpected(d.error());
    report.summary_csv = opt.out_dir / "summary.csv";
    (void)journal->record_event("start", fmt::format("{} spectra planned, {} done", steps.size(), done.size()));

    std::optional<Fault> fault;
    std::size_t last_sample = SIZE_MAX;
    for (const auto& step : steps) {
      if (done.count(step.index)) continue;
      if (auto s = stop_check(); !s) {
        fault = Fault{s.error().message, true};
        break;
      }
      if (last_sample != SIZE_MAX && step.sample != last_sample && plan.acquisition.delay_between_samples.count() > 0)
        if (auto p = laser->pause(plan.acquisition.delay_between_samples); !p) {
          fault = Fault{p.error().message, true};
          break;
        }
      if (last_sample == step.sample && step.repeat > 1 && plan.acquisition.delay_between_repeats.count() > 0)
        if (auto p = laser->pause(plan.acquisition.delay_between_repeats); !p) {
          fault = Fault{p.error().message, true};
          break;
        }
      last_sample = step.sample;
      auto row = take(step);
      if (!row) {
        // A stop request may surface as any device's own "cancelled" error: one reason for all.
        const bool stopped = row.error().code == Errc::cancelled || opt.stop.stop_requested();
        fault =
            Fault{stopped ? std::string("stopped by request") : fmt::format("{}: {}", step.stem, row.error().message),
                  stopped};
        break;
      }
      if (auto j = journal->record_done(*row); !j) {
        fault = Fault{j.error().message, false};
        break;
      }
      if (auto fl = sync_if_due(false); !fl) {
        fault = Fault{fl.error().message, false};
        break;
      }
      // The summary row is a convenience copy of the journal; a resume rebuilds the file.
      if (auto a = append_summary(*row); !a) {
        fault = Fault{a.error().message, false};
        break;
      }
      done.emplace(step.index, *row);
      ++done_here;
      progress(fmt::format("{} written", step.stem));
    }

    // Laser off first, whatever happened; then what was written goes to disk.
    const auto off = laser_off();
    if (auto fl = sync_if_due(true); !fl && !fault) fault = Fault{fl.error().message, false};
    const auto seen = worker->stop_verified();  // a status read after the off command
    report.laser_shutdown = off && seen ? "emission off (verified), disconnected"
                                        : "laser state UNKNOWN: the device stopped answering (" +
                                              (off ? seen.error().message : off.error().message) + "); check the laser";
    if (!off && !fault) fault = Fault{report.laser_shutdown, false};
    if (fault) {
      report.outcome = fault->stopped ? RunOutcome::stopped : RunOutcome::failed;
      report.reason = fault->reason;
      (void)journal->record_event(fault->stopped ? "stopped" : "fault", fault->reason);
      log((fault->stopped ? "stopped: " : "fault: ") + fault->reason);
    } else {
      report.outcome = RunOutcome::completed;
      if (auto w = write_summary(); !w) {
        report.outcome = RunOutcome::failed;
        report.reason = w.error().message;
      } else {
        (void)journal->record_event("completed", fmt::format("{} spectra", done.size()));
      }
    }
    for (const auto& [i, r] : done) report.spectra.push_back(r);
    progress(report.outcome == RunOutcome::completed ? "completed" : report.reason);
    return report;
  }

  // Group commit: one syncfs flushes the spectra files and the journal records together.
  Result<void> sync_if_due(bool force) {
    const auto now = Clock::now();
    if (!force && now - last_sync < opt.sync_interval) return {};
    last_sync = now;
    return StepFiles(opt.out_dir).flush();
  }

  Result<void> append_summary(const SummaryRow& row) {
    const auto path = opt.out_dir / "summary.csv";
    std::FILE* f = std::fopen(path.c_str(), "ae");
    if (!f) return fail(Errc::io_error, fmt::format("{}: cannot append: {}", path.string(), std::strerror(errno)));
    const auto line = format_summary_row(row) + "\n";
    const bool ok = std::fwrite(line.data(), 1, line.size(), f) == line.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed)
      return fail(Errc::io_error, fmt::format("{}: append failed: {}", path.string(), std::strerror(errno)));
    return {};
  }
};

}  // namespace

Result<RunReport> run_plan(const Plan& plan, const RunOptions& options) {
  Runner r(plan, options);
  return r.run();
}

}  // namespace ramanbench::core::batch
