// CameraSpectrometer: the Spectrometer interface over a FrameSource and a camera calibration.
// Exposure is set then read back (the achieved value is what the metadata records); after a
// change the frames the driver already queued are dropped; each acquire averages N band sums,
// subtracts the stored dark and counts saturated columns.
#include "ramanbench/instruments/camera_spectrometer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace ramanbench::instruments {
namespace {

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const auto t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, ms);
}

}  // namespace

CameraSpectrometer::CameraSpectrometer(std::unique_ptr<FrameSource> source, CameraCalibration calibration,
                                       CameraSpectrometerOptions options)
    : source_(std::move(source)), calibration_(std::move(calibration)), options_(std::move(options)) {}

Result<std::unique_ptr<CameraSpectrometer>> CameraSpectrometer::open(std::unique_ptr<FrameSource> source,
                                                                     CameraCalibration calibration,
                                                                     CameraSpectrometerOptions options) {
  if (!source) return fail(Errc::invalid_argument, "camera: no frame source");
  std::unique_ptr<CameraSpectrometer> s(
      new CameraSpectrometer(std::move(source), std::move(calibration), std::move(options)));
  auto& self = *s;
  self.notes_ = self.source_->setting_notes();
  // Drivers round or ignore settings they cannot do; say so once, the metadata keeps them too.
  for (const auto& n : self.notes_)
    std::fprintf(stderr, "ramanbench: %s: %s\n", self.source_->describe().c_str(), n.c_str());
  // The first frame fixes the pixel count and proves the source delivers at all.
  auto first = self.source_->grab(self.options_.frame_timeout);
  if (!first) return tl::unexpected(first.error());
  if (auto fits = check_calibration_fits(self.calibration_, first->width, first->height); !fits)
    return tl::unexpected(Error{fits.error().code, self.source_->describe() + ": " + fits.error().message});
  self.width_ = first->width;
  self.height_ = first->height;
  self.max_value_ = first->max_value();
  self.coeffs_ = self.calibration_.wavelength_coeffs;
  if (self.calibration_.exposure_us) {
    self.requested_ = Microseconds(static_cast<long long>(std::llround(*self.calibration_.exposure_us)));
    auto a = self.source_->set_exposure(self.requested_);
    if (a) {
      self.exposure_settable_ = true;
      self.achieved_exposure_us_ = a->achieved;
    } else {
      self.achieved_exposure_us_ = self.calibration_.exposure_us;  // files: what they were taken with
    }
  } else if (auto a = self.source_->set_exposure(Microseconds(20000)); a) {
    // No exposure in the calibration: a defined manual exposure rather than the driver's auto.
    self.exposure_settable_ = true;
    self.requested_ = Microseconds(20000);
    self.achieved_exposure_us_ = a->achieved;
  }
  if (self.calibration_.gain) {
    if (auto g = self.source_->set_gain(*self.calibration_.gain); g) self.achieved_gain_ = g->achieved;
  }
  self.pending_drops_ = self.exposure_settable_ ? std::max(self.source_->queued_frames(), 0) : 0;
  self.identity_ = self.options_.identity;
  if (self.identity_.vendor.empty()) self.identity_.vendor = "camera (" + self.source_->backend() + ")";
  if (self.identity_.model.empty()) self.identity_.model = self.calibration_.name;
  if (self.identity_.serial.empty()) self.identity_.serial = self.source_->describe();
  if (self.identity_.firmware.empty()) self.identity_.firmware = self.source_->backend();
  return s;
}

IntegrationLimits CameraSpectrometer::integration_limits() const {
  return {Microseconds(10), Microseconds(std::chrono::seconds(10))};
}

Microseconds CameraSpectrometer::integration() const {
  if (achieved_exposure_us_) return Microseconds(static_cast<long long>(std::llround(*achieved_exposure_us_)));
  return requested_;
}

Result<void> CameraSpectrometer::set_integration(Microseconds integration) {
  const auto lim = integration_limits();
  if (integration < lim.min || integration >= lim.max)
    return fail(Errc::invalid_argument, fmt::format("integration {} us outside {} ... {} us", integration.count(),
                                                    lim.min.count(), lim.max.count()));
  requested_ = integration;
  auto a = source_->set_exposure(integration);
  if (!a) {
    if (a.error().code != Errc::unsupported) return tl::unexpected(a.error());
    // Files: the frames keep the exposure they were taken with (the calibration's exposure_us,
    // when it says); the request is recorded and the difference noted once.
    if (achieved_exposure_us_ && std::fabs(*achieved_exposure_us_ - static_cast<double>(integration.count())) > 0.5) {
      const auto note = fmt::format("exposure requested {} us; the source has a fixed exposure of {} us",
                                    integration.count(), *achieved_exposure_us_);
      if (std::find(notes_.begin(), notes_.end(), note) == notes_.end()) {
        notes_.push_back(note);
        std::fprintf(stderr, "ramanbench: %s: %s\n", source_->describe().c_str(), note.c_str());
      }
    }
    return {};
  }
  achieved_exposure_us_ = a->achieved;
  if (a->achieved && std::fabs(*a->achieved - a->requested) > std::max(1.0, 0.01 * a->requested)) {
    const auto note = fmt::format("exposure requested {} us, camera reports {} us", a->requested, *a->achieved);
    notes_.push_back(note);
    std::fprintf(stderr, "ramanbench: %s: %s\n", source_->describe().c_str(), note.c_str());
  }
  pending_drops_ = std::max(options_.min_dropped_after_change, source_->queued_frames());
  ++generation_;
  return {};
}

Result<void> CameraSpectrometer::set_averaging(int scans) {
  if (scans < 1 || scans > 10000) return fail(Errc::invalid_argument, "averaging must be 1 ... 10000 scans");
  averaging_ = scans;
  return {};
}

std::optional<double> CameraSpectrometer::saturation_counts() const { return static_cast<double>(max_value_); }

Result<void> CameraSpectrometer::reconnect() {
  if (auto r = source_->reopen(); !r) return r;
  if (exposure_settable_) {
    if (auto a = source_->set_exposure(requested_); a) achieved_exposure_us_ = a->achieved;
    pending_drops_ = std::max(options_.min_dropped_after_change, source_->queued_frames());
  }
  return {};
}

Result<CameraImage> CameraSpectrometer::next_frame(std::stop_token stop) {
  if (stop.stop_requested()) return fail(Errc::cancelled, "acquisition cancelled");
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(integration()) + options_.frame_timeout;
  auto f = source_->grab(timeout);
  if (!f) {
    ++bad_frames_;
    return tl::unexpected(f.error());
  }
  if (f->width != width_ || f->height != height_) {
    ++bad_frames_;
    return fail(Errc::device, fmt::format("{}: frame is {}x{}, expected {}x{}", source_->describe(), f->width,
                                          f->height, width_, height_));
  }
  return f;
}

Result<void> CameraSpectrometer::drop_queued(std::stop_token stop) {
  while (pending_drops_ > 0) {
    auto f = next_frame(stop);
    if (!f) return tl::unexpected(f.error());
    --pending_drops_;
  }
  return {};
}

Result<CameraImage> CameraSpectrometer::grab_frame(std::stop_token stop) {
  if (auto d = drop_queued(stop); !d) return tl::unexpected(d.error());
  return next_frame(stop);
}

Result<void> CameraSpectrometer::acquire_dark(int frames, std::stop_token stop) {
  if (frames < 1) return fail(Errc::invalid_argument, "dark: at least 1 frame");
  if (auto d = drop_queued(stop); !d) return d;
  std::vector<double> acc(static_cast<std::size_t>(width_), 0.0);
  for (int k = 0; k < frames; ++k) {
    auto f = next_frame(stop);
    if (!f) return tl::unexpected(f.error());
    auto b = extract_band(*f, calibration_);
    if (!b) return tl::unexpected(b.error());
    for (std::size_t i = 0; i < acc.size(); ++i) acc[i] += b->sum[i];
  }
  for (auto& v : acc) v /= frames;
  set_dark(std::move(acc), frames);
  return {};
}

void CameraSpectrometer::set_dark(std::vector<double> dark_band, int frames) {
  dark_ = std::move(dark_band);
  dark_frames_ = frames;
}

Result<SpectrumFrame> CameraSpectrometer::acquire(const AcquireOptions& options, std::stop_token stop) {
  if (options.electric_dark)
    return fail(Errc::unsupported, "camera: no optically masked pixels (store a dark instead)");
  if (options.nonlinearity && !calibration_.response_gamma)
    return fail(Errc::unsupported,
                "camera: no linearity calibration ([response] gamma) for the nonlinearity correction");
  if (!dark_.empty() && dark_.size() != static_cast<std::size_t>(width_))
    return fail(Errc::invalid_argument,
                fmt::format("camera: stored dark has {} columns, frames have {}", dark_.size(), width_));
  if (auto d = drop_queued(stop); !d) return tl::unexpected(d.error());
  SpectrumFrame out;
  out.counts.assign(static_cast<std::size_t>(width_), 0.0);
  std::vector<std::uint8_t> saturated(static_cast<std::size_t>(width_), 0);
  for (int k = 0; k < averaging_; ++k) {
    auto f = next_frame(stop);
    if (!f) return tl::unexpected(f.error());
    auto b = extract_band(*f, calibration_);
    if (!b) return tl::unexpected(b.error());
    for (std::size_t i = 0; i < out.counts.size(); ++i) {
      out.counts[i] += b->sum[i];
      saturated[i] |= b->saturated[i];
    }
    if (k + 1 == averaging_) {
      out.raw.resize(b->sum.size());
      for (std::size_t i = 0; i < b->sum.size(); ++i)
        out.raw[i] = static_cast<std::uint16_t>(std::clamp(std::lround(b->sum[i]), 0L, 65535L));
    }
  }
  for (auto& v : out.counts) v /= averaging_;
  const auto& band = calibration_.band;
  if (band.straight())
    out.processing.push_back(
        fmt::format("camera band: rows {}..{} summed per column", band.first_row, band.first_row + band.rows - 1));
  else
    out.processing.push_back(
        fmt::format("camera band: {} rows along the calibrated centre, tilt {} smile {} "
                    "corrected by linear interpolation",
                    band.rows, band.line_tilt, band.line_smile));
  if (calibration_.flip_horizontal) out.processing.insert(out.processing.begin(), "camera: columns flipped");
  if (calibration_.response_gamma)
    out.processing.push_back(fmt::format("camera response linearised (gamma {})", *calibration_.response_gamma));
  if (!dark_.empty()) {
    for (std::size_t i = 0; i < out.counts.size(); ++i) out.counts[i] -= dark_[i];
    out.processing.push_back(fmt::format("dark subtracted (stored, mean of {} frames)", dark_frames_));
  }
  out.integration = integration();
  out.averaged = averaging_;
  out.settings_generation = generation_;
  out.saturated_pixels = static_cast<std::size_t>(std::count(saturated.begin(), saturated.end(), std::uint8_t{1}));
  out.timestamp_utc = utc_now();
  return out;
}

std::vector<std::pair<std::string, std::string>> CameraSpectrometer::settings_metadata() const {
  std::vector<std::pair<std::string, std::string>> m;
  m.emplace_back("camera_source", source_->describe());
  m.emplace_back("camera_backend", source_->backend());
  m.emplace_back("exposure_requested_us", std::to_string(requested_.count()));
  m.emplace_back("exposure_achieved_us", achieved_exposure_us_ ? fmt::format("{}", *achieved_exposure_us_) : "unknown");
  if (calibration_.gain)
    m.emplace_back("gain_achieved", achieved_gain_ ? fmt::format("{}", *achieved_gain_) : "unknown");
  m.emplace_back("camera_band_rows", std::to_string(calibration_.band.rows));
  m.emplace_back("intensity", calibration_.response_gamma ? "linearised (gamma calibration)"
                                                          : "qualitative (no linearity calibration)");
  if (!calibration_.source.empty()) m.emplace_back("camera_calibration", calibration_.source.string());
  for (std::size_t i = 0; i < notes_.size(); ++i) m.emplace_back(fmt::format("camera_note_{}", i + 1), notes_[i]);
  return m;
}

}  // namespace ramanbench::instruments
