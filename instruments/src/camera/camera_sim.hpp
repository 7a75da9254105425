// The simulated camera spectrometer: the project's simulated spectra (sample_library's expected
// signal, or emission lines of a lamp) rendered into 8-bit frames with a known band position,
// tilt, smile, response gamma and noise, behind the FrameSource seam. The renderer also returns
// the noise-free truth the tests compare against.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "ramanbench/instruments/camera_calibration.hpp"
#include "ramanbench/instruments/camera_frame.hpp"
#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/sample_library.hpp"
#include "ramanbench/spectra/reference_standards.hpp"

namespace ramanbench::instruments {

struct SimCameraOptics {
  int width = 1280;
  int height = 240;
  std::vector<double> wavelength_coeffs = {792.0, 0.19, -1.2e-5};  // true pixel -> nm
  std::vector<double> centre_row_coeffs = {120.0};                 // true band centre row vs column
  double line_tilt = 0;                 // columns per row from the band centre (slit image tilt)
  double line_smile = 0;                // columns per row^2
  double band_sigma_rows = 4.0;         // Gaussian height of the slit image
  double gamma = 2.2;                   // encoding: value = max * (linear / max)^(1/gamma)
  double black_level = 6;               // linear counts of an unlit pixel
  double read_noise = 1.2;              // linear counts
  double counts_per_electron = 0.0025;  // linear 8-bit counts per photo-electron (sets shot noise)
};

struct SimCameraScene {
  SampleModel sample;
  LaserIlluminationFn laser;                // empty = dark
  std::vector<spectra::EmissionLine> lamp;  // a lamp instead of the sample (calibration)
  double lamp_counts_per_ms = 0.6;          // linear peak counts per ms of the strongest line
  double lamp_fwhm_px = 2.6;
};

// The true, noise-free linear band signal per column for an ideal straight band of `rows` rows
// centred on the band: what a perfect extraction of a dark-subtracted frame gives.
struct SimCameraTruth {
  std::vector<double> column_signal;  // linear counts per column at the band's centre row
  std::vector<double> band_sum;       // column_signal x the row profile summed over the band
};

class SimCameraSource final : public FrameSource {
 public:
  SimCameraSource(SimCameraOptics optics, SimCameraScene scene, std::uint64_t seed = 1, Clock* clock = nullptr);

  [[nodiscard]] std::string describe() const override { return "sim:camera"; }
  [[nodiscard]] std::string backend() const override { return "simulator"; }
  Result<CameraImage> grab(std::chrono::milliseconds timeout) override;
  Result<AchievedControl> set_exposure(Microseconds exposure) override;
  Result<AchievedControl> set_gain(double gain) override;
  [[nodiscard]] int queued_frames() const override { return k_queue_depth; }
  Result<void> reopen() override;

  // The renderer (also for writing test frames): one noisy 8-bit frame.
  CameraImage render(double exposure_ms);
  [[nodiscard]] SimCameraTruth truth(double exposure_ms, int band_rows) const;
  // A calibration that matches these optics exactly (band of `rows` rows, true axis).
  [[nodiscard]] CameraCalibration matching_calibration(int rows) const;
  [[nodiscard]] const SimCameraOptics& optics() const { return optics_; }
  SimCameraScene& scene() { return scene_; }

  // Faults: frames stop arriving (grab times out), or come at another size.
  struct Faults {
    bool no_frames = false;
    std::optional<std::pair<int, int>> frame_size;
    int corrupt_next = 0;  // Errc::device "cannot decode" for the next N grabs
  } faults;

  static constexpr int k_queue_depth = 4;  // like a V4L2 driver: frames already captured

 private:
  [[nodiscard]] std::vector<double> column_signal(double exposure_ms, double column_offset) const;
  SimCameraOptics optics_;
  SimCameraScene scene_;
  std::mt19937_64 rng_;
  Clock* clock_;
  Clock::TimePoint next_frame_at_{};
  double exposure_us_ = 20000;
  double gain_ = 1;
  std::deque<double> queued_exposure_us_;  // exposures of the frames the "driver" already holds
};

}  // namespace ramanbench::instruments
