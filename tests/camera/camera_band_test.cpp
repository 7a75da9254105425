// The camera spectrometer against the simulated camera (no OpenCV I/O): band sum against the
// rendered truth, tilt/smile correction, dark subtraction, saturation, exposure changes with
// queued frames, and the bad sources (no frames, wrong size, cancel).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "camera_test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace ramanbench::camera_test;

namespace {

SimCameraScene polystyrene_scene(bool* laser_on, double power_mw = 100) {
  SimCameraScene s;
  s.sample = *find_sample("polystyrene");
  s.laser = laser(laser_on, power_mw);
  return s;
}

}  // namespace

TEST(CameraBand, BandSumEqualsTruthWithinNoise) {
  bool on = false;
  auto rig = make_rig({}, polystyrene_scene(&on));
  auto& cam = *rig->spectrometer;
  ASSERT_TRUE(cam.acquire_dark(32));
  on = true;
  ASSERT_TRUE(cam.set_averaging(32));
  auto a = cam.acquire();
  ASSERT_TRUE(a) << a.error().what();
  auto b = cam.acquire();
  ASSERT_TRUE(b) << b.error().what();
  on = false;  // what the stored dark itself contributes: dark frames minus the dark
  auto d = cam.acquire();
  ASSERT_TRUE(d) << d.error().what();
  on = true;
  const auto truth = rig->source->truth(20.0, 25);
  std::vector<double> diff, err;
  double sum_truth = 0, sum_meas = 0, peak = 0;
  for (std::size_t i = 0; i < truth.band_sum.size(); ++i) {
    diff.push_back((a->counts[i] - b->counts[i]) / std::sqrt(2.0));
    err.push_back(a->counts[i] - truth.band_sum[i]);
    sum_truth += truth.band_sum[i];
    sum_meas += a->counts[i];
    peak = std::max(peak, truth.band_sum[i]);
  }
  // Noise of one 32-frame average, plus the stored dark's own (half of dark-minus-dark's variance).
  const double noise = std::sqrt(std::pow(rms(diff), 2) + std::pow(rms(d->counts), 2) / 2);
  std::printf("band sum: noise %.3f, error vs truth %.3f (linear counts, ratio %.2f), peak %.1f, total ratio %.5f\n",
              noise, rms(err), rms(err) / noise, peak, sum_meas / sum_truth);
  EXPECT_GT(peak, 500.0);  // a real signal, far above the noise
  EXPECT_LT(rms(err), 1.25 * noise);
  EXPECT_NEAR(sum_meas / sum_truth, 1.0, 0.01);
  EXPECT_EQ(a->saturated_pixels, 0u);
  EXPECT_EQ(a->averaged, 32);
  EXPECT_EQ(a->integration, Microseconds(20000));
}

TEST(CameraBand, TiltAndSmileCorrectionRecoverLinePositions) {
  SimCameraOptics optics;
  optics.centre_row_coeffs = {112.0, 0.02, -1.4e-5};  // the band climbs 6 rows, then falls
  optics.line_tilt = 0.12;                            // columns per row across the band
  optics.line_smile = 0.03;                           // columns per row^2
  SimCameraScene scene;
  scene.lamp = neon_lines();
  scene.lamp_counts_per_ms = 11;
  auto rig = make_rig(optics, scene);
  auto& cam = *rig->spectrometer;
  ASSERT_TRUE(cam.set_averaging(8));
  auto corrected = cam.acquire();
  ASSERT_TRUE(corrected) << corrected.error().what();

  // The same frames read with a straight band through the band's mean row: no correction.
  auto straight = rig->source->matching_calibration(25);
  straight.band.centre_row_coeffs.clear();
  straight.band.line_tilt = straight.band.line_smile = 0;
  straight.band.first_row = 106;
  std::vector<double> uncorrected(static_cast<std::size_t>(optics.width), 0.0);
  for (int k = 0; k < 8; ++k) {
    auto f = cam.grab_frame();
    ASSERT_TRUE(f);
    auto b = extract_band(*f, straight);
    ASSERT_TRUE(b) << b.error().what();
    for (std::size_t i = 0; i < uncorrected.size(); ++i) uncorrected[i] += b->sum[i] / 8;
  }

  // Lines with no neighbour within 10 columns and well above the noise.
  std::vector<double> columns;
  for (const auto& l : scene.lamp) {
    double u = 0;
    {
      // the true column: invert the true pixel -> nm polynomial by bisection
      double lo = -50, hi = optics.width + 50.0;
      for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (spectra::evaluate_polynomial(optics.wavelength_coeffs, mid) < l.wavelength_nm_air ? lo : hi) = mid;
      }
      u = 0.5 * (lo + hi);
    }
    if (u > 20 && u < optics.width - 20) columns.push_back(u);
  }
  std::sort(columns.begin(), columns.end());
  std::vector<double> err_corr, err_uncorr;
  double worst_corr = 0, worst_uncorr = 0;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if ((i > 0 && columns[i] - columns[i - 1] < 10) || (i + 1 < columns.size() && columns[i + 1] - columns[i] < 10))
      continue;
    const auto x = static_cast<std::size_t>(std::lround(columns[i]));
    if (corrected->counts[x] < 150) continue;  // weak line: position dominated by noise
    auto pc = line_position(corrected->counts, columns[i]);
    auto pu = line_position(uncorrected, columns[i]);
    ASSERT_TRUE(pc && pu) << "line at column " << columns[i];
    err_corr.push_back(*pc - columns[i]);
    err_uncorr.push_back(*pu - columns[i]);
    worst_corr = std::max(worst_corr, std::fabs(*pc - columns[i]));
    worst_uncorr = std::max(worst_uncorr, std::fabs(*pu - columns[i]));
  }
  std::printf("%zu lines: corrected worst %.3f px (RMS %.3f), uncorrected worst %.3f px (RMS %.3f)\n", err_corr.size(),
              worst_corr, rms(err_corr), worst_uncorr, rms(err_uncorr));
  ASSERT_GE(err_corr.size(), 8u);
  EXPECT_LT(worst_corr, 0.2);
  EXPECT_GT(worst_uncorr, 0.3);  // the distortion is real: without the correction the test fails
}

TEST(CameraBand, StoredDarkIsSubtracted) {
  bool on = false;
  auto rig = make_rig({}, polystyrene_scene(&on));
  auto& cam = *rig->spectrometer;
  ASSERT_TRUE(cam.set_averaging(16));
  auto before = cam.acquire();
  ASSERT_TRUE(before);
  double mean_before = 0;
  for (double v : before->counts) mean_before += v / static_cast<double>(before->counts.size());
  // 25 rows of the black level (6 linear counts) each.
  EXPECT_NEAR(mean_before, 25 * 6.0, 3.0);
  ASSERT_TRUE(cam.acquire_dark(16));
  auto after = cam.acquire();
  ASSERT_TRUE(after);
  double mean_after = 0;
  for (double v : after->counts) mean_after += v / static_cast<double>(after->counts.size());
  EXPECT_NEAR(mean_after, 0.0, 0.5);
  EXPECT_NE(std::find_if(after->processing.begin(), after->processing.end(),
                         [](const std::string& p) { return p.find("dark subtracted") != std::string::npos; }),
            after->processing.end());
}

TEST(CameraBand, SaturatedColumnsAreFlagged) {
  bool on = true;
  auto rig = make_rig({}, polystyrene_scene(&on, 1500));
  auto& cam = *rig->spectrometer;
  auto f = cam.acquire();
  ASSERT_TRUE(f) << f.error().what();
  const auto truth = rig->source->truth(20.0, 25);
  // Saturated exactly where the band centre would exceed full scale (a margin for noise).
  std::size_t expected_min = 0, expected_max = 0;
  for (double s : truth.column_signal) {
    expected_min += s + 6 > 275 ? 1 : 0;
    expected_max += s + 6 > 235 ? 1 : 0;
  }
  std::printf("saturated %zu columns (expected %zu ... %zu)\n", f->saturated_pixels, expected_min, expected_max);
  EXPECT_GT(expected_min, 0u);
  EXPECT_GE(f->saturated_pixels, expected_min);
  EXPECT_LE(f->saturated_pixels, expected_max);
  const auto sp = to_spectrum(cam, *f);
  EXPECT_EQ(sp.meta.extra.at("saturated_pixels"), std::to_string(f->saturated_pixels));
  EXPECT_EQ(sp.meta.extra.at("saturation_counts"), "255");
}

TEST(CameraBand, ExposureIsSetThenReadBackAndQueuedFramesDropped) {
  bool on = true;
  auto rig = make_rig({}, polystyrene_scene(&on));
  auto& cam = *rig->spectrometer;
  ASSERT_TRUE(cam.acquire_dark(4));  // dark at 20 ms (laser on: a "dark" of the light is fine here)
  cam.clear_dark();
  auto at20 = cam.acquire();
  ASSERT_TRUE(at20);
  ASSERT_TRUE(cam.set_integration(Microseconds(40049)));
  EXPECT_EQ(cam.integration(), Microseconds(40000));  // the camera counts in 100 us
  auto at40 = cam.acquire();
  ASSERT_TRUE(at40);
  EXPECT_EQ(at40->integration, Microseconds(40000));
  EXPECT_GT(at40->settings_generation, at20->settings_generation);
  // Frames queued at 20 ms were dropped: the signal above the black level doubled.
  double s20 = 0, s40 = 0;
  for (std::size_t i = 0; i < at20->counts.size(); ++i) {
    s20 += at20->counts[i] - 150;
    s40 += at40->counts[i] - 150;
  }
  EXPECT_NEAR(s40 / s20, 2.0, 0.05);
  const auto sp = to_spectrum(cam, *at40, "polystyrene");
  EXPECT_EQ(sp.meta.extra.at("exposure_requested_us"), "40049");
  EXPECT_EQ(sp.meta.extra.at("exposure_achieved_us"), "40000");
  EXPECT_EQ(sp.meta.extra.at("intensity"), "linearised (gamma calibration)");
  ASSERT_TRUE(sp.meta.excitation_nm);
  EXPECT_DOUBLE_EQ(*sp.meta.excitation_nm, 785.0);
  EXPECT_DOUBLE_EQ(sp.x.front(), 792.0);
}

TEST(CameraBand, NoFramesIsATimeoutNotAHang) {
  bool on = true;
  auto rig = make_rig({}, polystyrene_scene(&on));
  rig->source->faults.no_frames = true;
  const auto t0 = rig->clock.now();
  auto f = rig->spectrometer->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::timeout);
  EXPECT_NE(f.error().message.find("no frame within"), std::string::npos) << f.error().message;
  // It waited the exposure plus the frame timeout on its clock, once.
  EXPECT_EQ(rig->clock.now() - t0, std::chrono::milliseconds(2020));
  EXPECT_EQ(rig->spectrometer->bad_frames(), 1u);
}

TEST(CameraBand, NoFramesWithTheRealClockReturns) {
  SimCameraScene scene;
  auto src = std::make_unique<SimCameraSource>(SimCameraOptics{}, scene, 1, nullptr);
  auto* raw = src.get();
  auto cal = src->matching_calibration(25);
  CameraSpectrometerOptions o;
  o.frame_timeout = std::chrono::milliseconds(50);
  auto cam = CameraSpectrometer::open(std::move(src), cal, o);
  ASSERT_TRUE(cam);
  raw->faults.no_frames = true;
  auto f = (*cam)->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::timeout);
}

TEST(CameraBand, NoFramesAtOpenIsAnError) {
  ManualClock clock;
  auto src = std::make_unique<SimCameraSource>(SimCameraOptics{}, SimCameraScene{}, 1, &clock);
  src->faults.no_frames = true;
  auto cal = src->matching_calibration(25);
  auto cam = CameraSpectrometer::open(std::move(src), cal);
  ASSERT_FALSE(cam);
  EXPECT_EQ(cam.error().code, Errc::timeout);
}

TEST(CameraBand, WrongFrameSizeNamesExpectedAndGot) {
  bool on = true;
  auto rig = make_rig({}, polystyrene_scene(&on));
  rig->source->faults.frame_size = std::pair{640, 480};
  auto f = rig->spectrometer->acquire();
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("frame is 640x480, expected 1280x240"), std::string::npos) << f.error().message;

  // A calibration for another sensor is refused at open, naming the keys.
  ManualClock clock;
  auto src = std::make_unique<SimCameraSource>(SimCameraOptics{}, SimCameraScene{}, 1, &clock);
  auto cal = src->matching_calibration(25);
  cal.width = 1920;
  cal.height = 1080;
  auto cam = CameraSpectrometer::open(std::move(src), cal);
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("frame is 1280x240, calibration expects 1920x1080 (device.width, device.height)"),
            std::string::npos)
      << cam.error().message;
}

TEST(CameraBand, BandOutsideTheFrameIsRefused) {
  ManualClock clock;
  auto src = std::make_unique<SimCameraSource>(SimCameraOptics{}, SimCameraScene{}, 1, &clock);
  auto cal = src->matching_calibration(25);
  cal.band.first_row = 230;
  auto cam = CameraSpectrometer::open(std::move(src), cal);
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("leaves the 240-row frame"), std::string::npos) << cam.error().message;
}

TEST(CameraBand, CorruptFrameAndCancelAreErrors) {
  bool on = true;
  auto rig = make_rig({}, polystyrene_scene(&on));
  rig->source->faults.corrupt_next = 1;
  auto f = rig->spectrometer->acquire();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, Errc::device);
  EXPECT_TRUE(rig->spectrometer->acquire());  // the next frame is fine again
  std::stop_source stop;
  stop.request_stop();
  auto c = rig->spectrometer->acquire({}, stop.get_token());
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, Errc::cancelled);
  AcquireOptions ed;
  ed.electric_dark = true;
  EXPECT_EQ(rig->spectrometer->acquire(ed).error().code, Errc::unsupported);
}
