// The simulated camera: renders the sample's expected Raman signal (sample_library) or a lamp's
// emission lines into 8-bit gamma-encoded frames — a Gaussian slit image along a (possibly
// curved) band, lines tilted/smiled across it, black level, shot and read noise, saturation —
// and behaves like a V4L2 camera: frames at the exposure cadence, four already queued when the
// exposure changes, exposure quantised to 100 us as V4L2's absolute exposure is.
#include "camera/camera_sim.hpp"

#include <algorithm>
#include <cmath>

#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::instruments {
namespace {

constexpr double k_grid = 8;  // signal samples per column (bands are >= 2 columns wide)

double solve_column(const std::vector<double>& coeffs, double nm, double width) {
  // Newton on the monotonic pixel -> nm polynomial, from a linear start.
  double u = (nm - coeffs[0]) / coeffs[1];
  for (int i = 0; i < 30; ++i) {
    double f = 0, df = 0, p = 1;
    for (std::size_t k = 0; k < coeffs.size(); ++k) {
      f += coeffs[k] * p;
      if (k + 1 < coeffs.size()) df += static_cast<double>(k + 1) * coeffs[k + 1] * p;
      p *= u;
    }
    if (df == 0) break;
    const double step = (f - nm) / df;
    u -= step;
    if (std::fabs(step) < 1e-10) break;
  }
  return std::clamp(u, -1e6, width + 1e6);
}

}  // namespace

SimCameraSource::SimCameraSource(SimCameraOptics optics, SimCameraScene scene, std::uint64_t seed, Clock* clock)
    : optics_(std::move(optics)),
      scene_(std::move(scene)),
      rng_(seed),
      clock_(clock ? clock : &SteadyClock::instance()) {
  queued_exposure_us_.assign(k_queue_depth, exposure_us_);
}

std::vector<double> SimCameraSource::column_signal(double exposure_ms, double column_offset) const {
  // Linear counts at the band centre on a grid of k_grid samples per column, starting at
  // column `column_offset`.
  const double span = optics_.width + 2 * -column_offset;
  const auto n = static_cast<std::size_t>(std::ceil(span * k_grid)) + 1;
  std::vector<double> out(n, 0.0);
  std::vector<double> nm(n);
  for (std::size_t i = 0; i < n; ++i)
    nm[i] = spectra::evaluate_polynomial(optics_.wavelength_coeffs, column_offset + static_cast<double>(i) / k_grid);
  const LaserIllumination laser = scene_.laser ? scene_.laser() : LaserIllumination{};
  if (laser.emitting && !scene_.sample.bands.empty()) {
    const auto e = expected_signal_e_per_ms(scene_.sample, laser, nm);
    for (std::size_t i = 0; i < n; ++i) out[i] = e[i] * exposure_ms * optics_.counts_per_electron * gain_;
  }
  if (!scene_.lamp.empty()) {
    double strongest = 0;
    for (const auto& l : scene_.lamp) strongest = std::max(strongest, l.relative_intensity);
    const double sigma = scene_.lamp_fwhm_px / 2.3548;
    for (const auto& l : scene_.lamp) {
      const double u0 = solve_column(optics_.wavelength_coeffs, l.wavelength_nm_air, optics_.width);
      if (u0 < column_offset - 10 || u0 > optics_.width - column_offset + 10) continue;
      const double a = scene_.lamp_counts_per_ms * exposure_ms * gain_ * l.relative_intensity / strongest;
      const auto lo = static_cast<long>(std::floor((u0 - 6 * sigma - column_offset) * k_grid));
      const auto hi = static_cast<long>(std::ceil((u0 + 6 * sigma - column_offset) * k_grid));
      for (long i = std::max(0L, lo); i <= std::min(static_cast<long>(n) - 1, hi); ++i) {
        const double z = (column_offset + static_cast<double>(i) / k_grid - u0) / sigma;
        out[static_cast<std::size_t>(i)] += a * std::exp(-0.5 * z * z);
      }
    }
  }
  return out;
}

CameraImage SimCameraSource::render(double exposure_ms) {
  const int w = optics_.width;
  const int h = optics_.height;
  CameraImage im = CameraImage::blank(w, h, 1, 8);
  constexpr double offset = -16;  // the shear reaches this far beyond the sensor edges
  const auto sig = column_signal(exposure_ms, offset);
  const auto sample_at = [&](double u) {
    const double g = (u - offset) * k_grid;
    if (g <= 0) return sig.front();
    const auto i = static_cast<std::size_t>(g);
    if (i + 1 >= sig.size()) return sig.back();
    const double f = g - static_cast<double>(i);
    return sig[i] * (1 - f) + sig[i + 1] * f;
  };
  std::normal_distribution<double> unit(0.0, 1.0);
  const double max = 255;
  const double inv_gamma = 1.0 / optics_.gamma;
  const double inv_two_sigma2 = 0.5 / (optics_.band_sigma_rows * optics_.band_sigma_rows);
  std::vector<double> centre(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x)
    centre[static_cast<std::size_t>(x)] = spectra::evaluate_polynomial(optics_.centre_row_coeffs, x);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d = y - centre[static_cast<std::size_t>(x)];
      const double profile = std::exp(-d * d * inv_two_sigma2);
      double light = 0;
      if (profile > 1e-6) light = sample_at(x - (optics_.line_tilt * d + optics_.line_smile * d * d)) * profile;
      const double var = light * optics_.counts_per_electron + optics_.read_noise * optics_.read_noise;
      const double linear = optics_.black_level + light + std::sqrt(var) * unit(rng_);
      const double v = max * std::pow(std::clamp(linear / max, 0.0, 1.0), inv_gamma);
      im.at(x, y) = static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return im;
}

SimCameraTruth SimCameraSource::truth(double exposure_ms, int band_rows) const {
  SimCameraTruth t;
  const auto sig = column_signal(exposure_ms, 0);
  double profile_sum = 0;
  const double half = (band_rows - 1) / 2.0;
  for (int k = 0; k < band_rows; ++k) {
    const double d = k - half;
    profile_sum += std::exp(-0.5 * d * d / (optics_.band_sigma_rows * optics_.band_sigma_rows));
  }
  t.column_signal.resize(static_cast<std::size_t>(optics_.width));
  t.band_sum.resize(t.column_signal.size());
  for (std::size_t x = 0; x < t.column_signal.size(); ++x) {
    t.column_signal[x] = sig[x * static_cast<std::size_t>(k_grid)];
    t.band_sum[x] = t.column_signal[x] * profile_sum;
  }
  return t;
}

CameraCalibration SimCameraSource::matching_calibration(int rows) const {
  CameraCalibration c;
  c.name = "simulated camera spectrometer";
  c.width = optics_.width;
  c.height = optics_.height;
  c.pixel_format = "GREY";
  const double half = (rows - 1) / 2.0;
  if (optics_.centre_row_coeffs.size() == 1 && optics_.line_tilt == 0 && optics_.line_smile == 0 &&
      std::fabs(optics_.centre_row_coeffs[0] - half - std::round(optics_.centre_row_coeffs[0] - half)) < 1e-9) {
    c.band.first_row = static_cast<int>(std::lround(optics_.centre_row_coeffs[0] - half));
  } else {
    c.band.centre_row_coeffs = optics_.centre_row_coeffs;
    c.band.line_tilt = optics_.line_tilt;
    c.band.line_smile = optics_.line_smile;
  }
  c.band.rows = rows;
  c.wavelength_coeffs = optics_.wavelength_coeffs;
  c.response_gamma = optics_.gamma;
  if (scene_.laser) {
    const auto l = scene_.laser();
    if (l.wavelength_nm > 0) c.excitation_nm = l.wavelength_nm;
  }
  return c;
}

Result<CameraImage> SimCameraSource::grab(std::chrono::milliseconds timeout) {
  if (faults.no_frames) {
    clock_->sleep_until(clock_->now() + timeout);
    return fail(Errc::timeout, "sim:camera: no frame within " + std::to_string(timeout.count()) + " ms");
  }
  if (faults.corrupt_next > 0) {
    --faults.corrupt_next;
    return fail(Errc::device, "sim:camera: frame cannot be decoded (corrupt buffer)");
  }
  // Frames come at the exposure cadence; the oldest queued one is delivered.
  const double exposure_us = queued_exposure_us_.front();
  queued_exposure_us_.pop_front();
  queued_exposure_us_.push_back(exposure_us_);
  const auto period = std::chrono::duration_cast<Clock::Duration>(
      std::chrono::duration<double, std::micro>(std::max(exposure_us, 1000.0)));
  const auto now = clock_->now();
  if (next_frame_at_ < now) next_frame_at_ = now;
  clock_->sleep_until(next_frame_at_);
  next_frame_at_ += period;
  if (faults.frame_size) {
    const auto [fw, fh] = *faults.frame_size;
    return CameraImage::blank(fw, fh, 1, 8);
  }
  return render(exposure_us / 1000.0);
}

Result<AchievedControl> SimCameraSource::set_exposure(Microseconds exposure) {
  AchievedControl a{static_cast<double>(exposure.count()), std::nullopt};
  // V4L2 absolute exposure counts in 100 us units: the camera rounds.
  exposure_us_ = std::clamp(std::round(a.requested / 100.0) * 100.0, 100.0, 10e6);
  a.achieved = exposure_us_;
  return a;
}

Result<AchievedControl> SimCameraSource::set_gain(double gain) {
  gain_ = std::clamp(gain, 1.0, 16.0);
  return AchievedControl{gain, gain_};
}

Result<void> SimCameraSource::reopen() {
  queued_exposure_us_.assign(k_queue_depth, exposure_us_);
  return {};
}

}  // namespace ramanbench::instruments
