// One batch step at the instruments (acquisition_step.hpp).
#include "acquisition_step.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ramanbench/core/series/run_series.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::core::batch {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using instruments::LaserState;
using Clock = std::chrono::steady_clock;

Result<instruments::Spectrometer*> AcquisitionStep::spectrometer(const std::string& uri) {
  if (auto it = spectrometers_.find(uri); it != spectrometers_.end()) return it->second.get();
  instruments::SpectrometerOpenOptions so;
  so.virtual_time = opt_.virtual_time;
  so.laser = laser_.illumination();
  auto d = instruments::open_spectrometer(uri, so);
  if (!d) return fail(d.error().code, fmt::format("spectrometer '{}': {}", uri, d.error().message));
  auto* raw = d->get();
  spectrometers_.emplace(uri, std::move(*d));
  return raw;
}

Result<instruments::SpectrumFrame> AcquisitionStep::acquire(instruments::Spectrometer& dev, const std::string& uri) {
  laser_.renew();
  auto f = dev.acquire({plan_.acquisition.electric_dark, plan_.acquisition.nonlinearity}, opt_.stop);
  laser_.renew();
  if (f) return f;
  if (f.error().code == Errc::cancelled || opt_.stop.stop_requested()) return f;
  // One reconnect (an unplug and replug, or a glitch); a second failure ends the run.
  log_(fmt::format("spectrometer '{}': {}; reconnecting", uri, f.error().message));
  if (auto r = dev.reconnect(); !r)
    return fail(Errc::device, fmt::format("spectrometer '{}' lost ({}); reconnect failed: {}", uri, f.error().message,
                                          r.error().message));
  auto again = dev.acquire({plan_.acquisition.electric_dark, plan_.acquisition.nonlinearity}, opt_.stop);
  if (!again) return fail(Errc::device, fmt::format("spectrometer '{}': {}", uri, again.error().message));
  return again;
}

Result<void> AcquisitionStep::configure(instruments::Spectrometer& dev, double integration_ms, int accumulations) {
  const auto us = base::microseconds_from_ms(integration_ms);
  if (dev.integration() != us)
    if (auto r = dev.set_integration(us); !r)
      return fail(r.error().code, fmt::format("integration_ms {}: {}", integration_ms, r.error().message));
  if (dev.averaging() != accumulations)
    if (auto r = dev.set_averaging(accumulations); !r)
      return fail(r.error().code, fmt::format("accumulations {}: {}", accumulations, r.error().message));
  return {};
}

Result<const std::vector<double>*> AcquisitionStep::dark_for(instruments::Spectrometer& dev, const std::string& uri,
                                                             double integration_ms, int accumulations) {
  const auto key = fmt::format("{}|{}|{}", uri, integration_ms, accumulations);
  if (auto it = darks_.find(key); it != darks_.end()) return &it->second;
  // Darks need the laser off; it comes back on (and settles) for the next spectrum.
  if (auto w = laser_.off_and_dark(); !w) return tl::unexpected(w.error());
  progress_(fmt::format("dark frames ({} x {} ms)", plan_.acquisition.dark_frames, integration_ms));
  std::vector<double> sum;
  for (int i = 0; i < plan_.acquisition.dark_frames; ++i) {
    auto f = acquire(dev, uri);
    if (!f) return tl::unexpected(f.error());
    if (sum.empty()) sum.assign(f->counts.size(), 0.0);
    for (std::size_t k = 0; k < sum.size() && k < f->counts.size(); ++k) sum[k] += f->counts[k];
    laser_.renew();
  }
  for (auto& v : sum) v /= plan_.acquisition.dark_frames;
  return &darks_.emplace(key, std::move(sum)).first->second;
}

Result<TakenStep> AcquisitionStep::take(const Step& step) {
  const auto& s = plan_.samples[step.sample];
  const auto& ex = s.excitations[step.excitation];
  const auto& uri = spectrometer_for(plan_, step);
  const double integration_ms = s.integration_ms.value_or(plan_.acquisition.integration_ms);
  const int accumulations = s.accumulations.value_or(plan_.acquisition.accumulations);
  const auto label = fmt::format("{} {:.2f} nm repeat {}/{}", s.name, ex.wavelength_nm, step.repeat, s.repeats);

  auto dev = spectrometer(uri);
  if (!dev) return tl::unexpected(dev.error());
  if (auto c = configure(**dev, integration_ms, accumulations); !c) return tl::unexpected(c.error());
  const std::vector<double>* dark = nullptr;
  if (plan_.acquisition.dark_frames > 0) {
    auto d = dark_for(**dev, uri, integration_ms, accumulations);
    if (!d) return tl::unexpected(d.error());
    dark = *d;
  }
  progress_(label + ": laser");
  const double power = laser_.power_setpoint_mw() > 0 && s.target_power_at_sample_mw && power_reader_ &&
                               std::abs(laser_.wavelength_setpoint_nm() - ex.wavelength_nm) < 1e-9
                           ? laser_.power_setpoint_mw()  // keep the regulated set-point between repeats
                           : ex.power_mw;
  auto changed = laser_.set(ex.wavelength_nm, power);
  if (!changed) return tl::unexpected(changed.error());
  if (*changed) {
    if (s.target_power_at_sample_mw && power_reader_)
      if (auto r = laser_.regulate(*s.target_power_at_sample_mw, ex.wavelength_nm, power_reader_); !r)
        return tl::unexpected(r.error());
    for (int i = 0; i < plan_.acquisition.throwaway_frames; ++i) {
      auto f = acquire(**dev, uri);
      if (!f) return tl::unexpected(f.error());
    }
  }
  std::optional<double> at_sample;
  if (power_reader_) {
    auto m = power_reader_();
    if (!m) return fail(m.error().code, fmt::format("power meter: {}", m.error().message));
    at_sample = *m;
  }
  if (s.series_frames) {
    auto row = take_series(step, **dev, uri, integration_ms, at_sample);
    if (!row) return tl::unexpected(row.error());
    return TakenStep{std::move(*row), label, std::nullopt, nullptr};
  }
  progress_(label + ": acquiring");
  const auto before = laser_.snapshot();
  auto frame = acquire(**dev, uri);
  if (!frame) return tl::unexpected(frame.error());
  // A spectrum is only good if the laser emitted throughout its exposure: it counts once a
  // status read after the exposure ended still shows EMITTING (at most one poll period).
  const auto exposure_end = Clock::now();
  if (auto w = laser_.await_status_after(exposure_end); !w) return tl::unexpected(w.error());
  if (auto c = laser_.check_emitting(); !c) return tl::unexpected(c.error());
  const auto after = laser_.snapshot();
  if (after->status.state != LaserState::emitting)
    return fail(Errc::safety, fmt::format("laser left EMITTING during the exposure ({})", emission_fault(*after)));

  if (frame->saturated_pixels > 0)
    log_(fmt::format("warning: {}: {} saturated pixels (lower power_mw or integration_ms)", step.stem,
                     frame->saturated_pixels));
  auto spectrum = instruments::to_spectrum(**dev, *frame, s.name);
  auto& m = spectrum.meta;
  m.title = fmt::format("{} {} {:.2f} nm repeat {}", plan_.name, s.name, ex.wavelength_nm, step.repeat);
  m.excitation_nm = after->status.actual_wavelength_nm.value_or(ex.wavelength_nm);
  m.laser_power_mw = after->status.actual_power_mw.value_or(laser_.power_setpoint_mw());
  m.software_version = opt_.software_version;
  m.extra["plan"] = plan_.name;
  m.extra["plan_hash"] = fmt::format("{:016x}", plan_.hash);
  m.extra["step"] = std::to_string(step.index);
  m.extra["repeat"] = std::to_string(step.repeat);
  m.extra["laser"] = before->identity.model + " (" + plan_.instruments.laser_uri + ")";
  m.extra["laser_setpoint_mw"] = spectra::format_double(laser_.power_setpoint_mw());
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

  return TakenStep{std::move(row), label, std::move(spectrum), dark};
}

// Series mode: the laser is set and settled; the recorder streams every exposure to one file.
Result<SummaryRow> AcquisitionStep::take_series(const Step& step, instruments::Spectrometer& dev,
                                                const std::string& uri, double integration_ms,
                                                std::optional<double> at_sample) {
  const auto& s = plan_.samples[step.sample];
  const auto& ex = s.excitations[step.excitation];
  const std::string name = step.stem + (s.series_format == "csv" ? ".series.csv" : ".h5");
  const fs::path path = opt_.out_dir / name;
  // A series a crash cut short is continued after its last complete frame on --resume; a
  // file that cannot be continued stops the run with the reason (series_writer.hpp).
  series::SeriesOptions so;
  so.writer.resume = opt_.resume;
  if (!opt_.resume) {
    std::error_code ec;
    fs::remove(path, ec);
  }
  progress_(fmt::format("{} {:.2f} nm repeat {}/{}: series of {}", s.name, ex.wavelength_nm, step.repeat, s.repeats,
                        *s.series_frames));
  so.frames = static_cast<std::uint64_t>(*s.series_frames);
  so.integration = base::microseconds_from_ms(integration_ms);
  so.out = path;
  const auto before = laser_.snapshot();
  so.excitation_nm = before->status.actual_wavelength_nm.value_or(ex.wavelength_nm);
  so.power_mw = before->status.actual_power_mw.value_or(laser_.power_setpoint_mw());
  // A series outlasts the laser's application lease: renew it every frame, and end the
  // series as soon as the laser stops emitting (interlock, fault, lost link).
  so.on_frame = [this]() -> Result<void> {
    laser_.renew();
    return laser_.check_emitting();
  };
  auto rep = series::run_series(dev, so, opt_.stop);
  if (!rep) return fail(rep.error().code, fmt::format("{}: {}", step.stem, rep.error().message));
  if (rep->continued)
    log_(fmt::format(
        "{}: continued {} after its {} complete frames{}", step.stem, name, rep->continued->frames,
        rep->continued->rows_cut ? fmt::format(" ({} incomplete rows cut)", rep->continued->rows_cut) : ""));
  if (auto c = laser_.check_emitting(); !c) return tl::unexpected(c.error());
  if (rep->stats.overflowed())
    log_(fmt::format("warning: {}: series dropped {} of {} frames (ring overflow)", step.stem,
                     rep->stats.frames_dropped, rep->stats.frames_acquired));
  log_(fmt::format("{}: {} frames in {:.2f} s -> {}", step.stem,
                   rep->stats.frames_written + (rep->continued ? rep->continued->frames : 0),
                   std::chrono::duration<double>(rep->elapsed).count(), name));
  SummaryRow row = summary_row(step, integration_ms, 1, at_sample,
                               dev.identity().model + " " + dev.identity().serial + " (" + uri + ")");
  row.files = {name};
  return row;
}

// The summary row of a step, built in this one place for single spectra and series.
SummaryRow AcquisitionStep::summary_row(const Step& step, double integration_ms, int accumulations,
                                        std::optional<double> at_sample, std::string spectrometer) const {
  const auto& s = plan_.samples[step.sample];
  SummaryRow row;
  row.step = step.index;
  row.sample = s.name;
  row.excitation_nm = s.excitations[step.excitation].wavelength_nm;
  row.repeat = step.repeat;
  row.file = step.stem;
  row.integration_ms = integration_ms;
  row.accumulations = accumulations;
  row.power_mw = laser_.power_setpoint_mw();
  row.power_at_sample_mw = at_sample;
  row.spectrometer = std::move(spectrometer);
  return row;
}

}  // namespace ramanbench::core::batch
