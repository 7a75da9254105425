// The camera spectrometer's spectra through spectra's calibration code: pixel -> nm fitted from
// a rendered neon lamp frame against the rendered truth, and a rendered polystyrene frame whose
// ASTM E1840 bands must come out at the right Raman shift.
#include <gtest/gtest.h>

#include <cmath>

#include "camera_test_support.hpp"
#include "ramanbench/spectra/xaxis_calibration.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace ramanbench::camera_test;

TEST(CameraPipeline, NeonLampFrameFitsPixelToNmWithinFiveHundredthsOfANm) {
  SimCameraOptics optics;
  optics.centre_row_coeffs = {118.0, 0.01, -6e-6};
  optics.line_tilt = 0.05;
  optics.line_smile = 0.01;
  SimCameraScene scene;
  scene.lamp = neon_lines();
  scene.lamp_counts_per_ms = 11;
  auto rig = make_rig(optics, scene);
  auto& cam = *rig->spectrometer;
  // Eight dark frames (lamp off), then eight lamp frames.
  const auto lamp = scene.lamp;
  rig->source->scene().lamp.clear();
  std::vector<CameraImage> dark_frames, frames;
  for (int k = 0; k < 8; ++k) {
    auto f = cam.grab_frame();
    ASSERT_TRUE(f) << f.error().what();
    dark_frames.push_back(std::move(*f));
  }
  rig->source->scene().lamp = lamp;
  for (int k = 0; k < 8; ++k) {
    auto f = cam.grab_frame();
    ASSERT_TRUE(f) << f.error().what();
    frames.push_back(std::move(*f));
  }
  auto dark = average_band(dark_frames, cam.calibration());
  ASSERT_TRUE(dark);

  // Start from coefficients 1.1 nm and 0.3 % off, as an uncalibrated camera would be.
  auto rough = cam.calibration();
  rough.wavelength_coeffs = {optics.wavelength_coeffs[0] + 1.1, optics.wavelength_coeffs[1] * 1.003,
                             optics.wavelength_coeffs[2]};
  auto fit = calibrate_camera_wavelength(frames, rough, lamp, *dark);
  ASSERT_TRUE(fit) << fit.error().what();
  std::vector<double> err;
  for (int x = 0; x < optics.width; ++x)
    err.push_back(spectra::evaluate_polynomial(fit->updated.wavelength_coeffs, x) -
                  spectra::evaluate_polynomial(optics.wavelength_coeffs, x));
  std::printf("neon fit: %zu lines, order %d, line RMS %.4f nm, CV RMS %.4f nm, axis vs truth RMS %.4f nm\n",
              fit->fit.lines_used, fit->fit.order, fit->fit.rms_nm, fit->fit.cv_rms_nm, rms(err));
  EXPECT_GE(fit->fit.lines_used, 10u);
  EXPECT_LT(rms(err), 0.05);
  EXPECT_LT(fit->fit.rms_nm, 0.05);
  // The rough start alone is far off: the fit did the work.
  std::vector<double> err_rough;
  for (int x = 0; x < optics.width; ++x)
    err_rough.push_back(spectra::evaluate_polynomial(rough.wavelength_coeffs, x) -
                        spectra::evaluate_polynomial(optics.wavelength_coeffs, x));
  EXPECT_GT(rms(err_rough), 1.0);
  // The updated calibration writes and reads back with the new coefficients.
  auto back = parse_camera_calibration(format_camera_calibration(fit->updated), "fitted.toml");
  ASSERT_TRUE(back) << back.error().what();
  ASSERT_EQ(back->wavelength_coeffs.size(), fit->updated.wavelength_coeffs.size());
  for (std::size_t i = 0; i < back->wavelength_coeffs.size(); ++i)
    EXPECT_DOUBLE_EQ(back->wavelength_coeffs[i], fit->updated.wavelength_coeffs[i]);
}

TEST(CameraPipeline, PolystyreneFrameShowsTheAstmBandsAtTheRightShift) {
  bool on = false;
  SimCameraScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = laser(&on);
  auto rig = make_rig({}, scene);
  auto& cam = *rig->spectrometer;
  ASSERT_TRUE(cam.acquire_dark(16));
  on = true;
  ASSERT_TRUE(cam.set_averaging(16));
  auto f = cam.acquire();
  ASSERT_TRUE(f) << f.error().what();
  auto sp = to_spectrum(cam, *f, "polystyrene");
  ASSERT_TRUE(sp.meta.excitation_nm);
  std::vector<double> shift(sp.x.size());
  for (std::size_t i = 0; i < shift.size(); ++i) shift[i] = 1e7 / *sp.meta.excitation_nm - 1e7 / sp.x[i];
  auto standards = spectra::load_reference_standards(assets_dir() / "calibration/reference_standards.json");
  ASSERT_TRUE(standards) << standards.error().what();
  auto ps = spectra::find_standard(*standards, "polystyrene");
  ASSERT_TRUE(ps);
  auto bands = spectra::match_reference_bands(shift, sp.y, *ps);
  ASSERT_TRUE(bands) << bands.error().what();
  std::vector<double> residuals;
  for (const auto& b : *bands) {
    std::printf("  %7.1f cm-1: measured %8.2f (%+.2f)\n", b.reference_cm1, b.measured_cm1,
                b.measured_cm1 - b.reference_cm1);
    residuals.push_back(b.measured_cm1 - b.reference_cm1);
  }
  std::printf("polystyrene: %zu ASTM bands, RMS %.3f cm-1 (camera sampling %.2f cm-1/px at 1000 cm-1)\n", bands->size(),
              rms(residuals), shift[601] - shift[600]);
  EXPECT_GE(bands->size(), 8u);
  EXPECT_LT(rms(residuals), 0.5);
  for (double r : residuals) EXPECT_LT(std::fabs(r), 1.0);
}
