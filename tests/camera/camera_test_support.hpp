// Helpers for the camera tests: a simulated camera spectrometer on a manual clock, line
// positions by a three-point Gaussian fit, RMS.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <vector>

#include "camera/camera_sim.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/instruments/camera_spectrometer.hpp"

namespace ramanbench::camera_test {

using base::assets_dir;

inline std::vector<spectra::EmissionLine> neon_lines() {
  auto l = spectra::load_emission_lines(assets_dir() / "calibration/neon_lines_nist.csv");
  EXPECT_TRUE(l) << l.error().what();
  return l ? *l : std::vector<spectra::EmissionLine>{};
}

inline instruments::LaserIlluminationFn laser(bool* on, double power_mw = 100) {
  return [on, power_mw] { return instruments::LaserIllumination{*on, power_mw, 785}; };
}

// The source stays owned by the spectrometer; `source` points at it for faults and truth.
struct SimRig {
  instruments::ManualClock clock;
  instruments::SimCameraSource* source = nullptr;
  std::unique_ptr<instruments::CameraSpectrometer> spectrometer;
};

inline std::unique_ptr<SimRig> make_rig(instruments::SimCameraOptics optics, instruments::SimCameraScene scene,
                                        std::optional<instruments::CameraCalibration> calibration = {},
                                        std::uint64_t seed = 7) {
  auto rig = std::make_unique<SimRig>();
  auto src = std::make_unique<instruments::SimCameraSource>(std::move(optics), std::move(scene), seed, &rig->clock);
  rig->source = src.get();
  auto cal = calibration ? *calibration : src->matching_calibration(25);
  cal.exposure_us = 20000;
  instruments::CameraSpectrometerOptions o;
  auto s = instruments::CameraSpectrometer::open(std::move(src), cal, o);
  EXPECT_TRUE(s) << s.error().what();
  if (s) rig->spectrometer = std::move(*s);
  return rig;
}

inline double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0 : std::sqrt(s / static_cast<double>(v.size()));
}

// Sub-pixel position of the maximum near `guess`: a parabola through the logs of the three
// samples around it (exact for a sampled Gaussian).
inline std::optional<double> line_position(const std::vector<double>& y, double guess) {
  const auto g = static_cast<long>(std::lround(guess));
  long best = -1;
  for (long i = g - 3; i <= g + 3; ++i)
    if (i >= 1 && i + 1 < static_cast<long>(y.size()) &&
        (best < 0 || y[static_cast<std::size_t>(i)] > y[static_cast<std::size_t>(best)]))
      best = i;
  if (best < 0) return std::nullopt;
  const double a = y[static_cast<std::size_t>(best - 1)], b = y[static_cast<std::size_t>(best)],
               c = y[static_cast<std::size_t>(best + 1)];
  if (a <= 0 || b <= 0 || c <= 0) return std::nullopt;
  const double la = std::log(a), lb = std::log(b), lc = std::log(c);
  const double den = la - 2 * lb + lc;
  if (den >= 0) return std::nullopt;
  return static_cast<double>(best) + 0.5 * (la - lc) / den;
}

}  // namespace ramanbench::camera_test
