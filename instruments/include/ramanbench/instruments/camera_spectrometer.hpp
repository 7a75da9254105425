// The camera-sensor spectrometer: frames from a FrameSource, the calibrated row band summed per
// column (with tilt/smile correction, response linearisation and a stored dark), behind the
// same Spectrometer interface as the USB instruments; and the lamp calibration of its
// pixel -> nm axis with spectra's emission-line fit.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/instruments/camera_calibration.hpp"
#include "ramanbench/instruments/camera_frame.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/spectra/xaxis_calibration.hpp"

namespace ramanbench::instruments {

// One frame's band, per column: the sum over the band rows (linearised when the calibration has
// a response gamma) and whether any band pixel sat at the sensor maximum.
struct BandSpectrum {
  std::vector<double> sum;
  std::vector<std::uint8_t> saturated;  // 1 = a band pixel at max_value in this column
  [[nodiscard]] std::size_t saturated_columns() const;
};

// Errc::invalid_argument "frame is WxH, calibration expects WxH" when the sizes disagree.
Result<BandSpectrum> extract_band(const CameraImage& frame, const CameraCalibration& calibration);

// The dark of a band: the band sums of `frames` averaged (the laser must be off).
Result<std::vector<double>> average_band(std::span<const CameraImage> frames, const CameraCalibration& calibration);

struct CameraSpectrometerOptions {
  std::chrono::milliseconds frame_timeout{2000};  // beyond the exposure, per frame
  int min_dropped_after_change = 4;               // V4L2 queues frames taken with old settings
  SpectrometerIdentity identity;                  // vendor/model/serial; filled from the source if empty
};

class CameraSpectrometer final : public Spectrometer {
 public:
  static Result<std::unique_ptr<CameraSpectrometer>> open(std::unique_ptr<FrameSource> source,
                                                          CameraCalibration calibration,
                                                          CameraSpectrometerOptions options = {});

  [[nodiscard]] const SpectrometerIdentity& identity() const override { return identity_; }
  [[nodiscard]] std::size_t pixel_count() const override { return static_cast<std::size_t>(width_); }
  [[nodiscard]] const std::vector<double>& wavelength_coeffs() const override { return coeffs_; }
  [[nodiscard]] IntegrationLimits integration_limits() const override;
  [[nodiscard]] Microseconds integration() const override;
  Result<void> set_integration(Microseconds integration) override;
  Result<void> set_averaging(int scans) override;
  [[nodiscard]] int averaging() const override { return averaging_; }
  Result<SpectrumFrame> acquire(const AcquireOptions& options = {}, std::stop_token stop = {}) override;
  [[nodiscard]] std::optional<double> excitation_nm() const override { return calibration_.excitation_nm; }
  [[nodiscard]] std::optional<double> saturation_counts() const override;
  Result<void> reconnect() override;
  [[nodiscard]] std::uint64_t bad_frames() const override { return bad_frames_; }

  // Grabs `frames` frames (laser off!) and stores their averaged band as the dark.
  Result<void> acquire_dark(int frames, std::stop_token stop = {});
  void set_dark(std::vector<double> dark_band, int frames);
  void clear_dark() { dark_.clear(); }
  [[nodiscard]] bool has_dark() const { return !dark_.empty(); }
  [[nodiscard]] const std::vector<double>& dark() const { return dark_; }
  // One raw frame (for calibration flows and inspection), after any pending drops.
  Result<CameraImage> grab_frame(std::stop_token stop = {});
  [[nodiscard]] const CameraCalibration& calibration() const { return calibration_; }
  // Achieved settings and backend notes, as the spectrum metadata records them.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings_metadata() const override;

 private:
  CameraSpectrometer(std::unique_ptr<FrameSource> source, CameraCalibration calibration,
                     CameraSpectrometerOptions options);
  Result<CameraImage> next_frame(std::stop_token stop);
  Result<void> drop_queued(std::stop_token stop);

  std::unique_ptr<FrameSource> source_;
  CameraCalibration calibration_;
  CameraSpectrometerOptions options_;
  SpectrometerIdentity identity_;
  std::vector<double> coeffs_;
  int width_ = 0;
  int height_ = 0;
  std::uint16_t max_value_ = 255;
  Microseconds requested_{0};
  std::optional<double> achieved_exposure_us_;
  std::optional<double> achieved_gain_;
  bool exposure_settable_ = false;
  int averaging_ = 1;
  int pending_drops_ = 0;
  std::vector<double> dark_;
  int dark_frames_ = 0;
  std::uint64_t generation_ = 0;
  std::uint64_t bad_frames_ = 0;
  std::vector<std::string> notes_;
};

// camera://0, camera:///dev/video0 [?calibration=FILE&exposure_us=N&gain=G],
// camera-file://PATTERN_OR_VIDEO?calibration=FILE[&loop=0], and
// sim:camera?sample=NAME&laser=NM:MW|off&lamp=neon&seed=N (a simulated camera, camera_sim.hpp).
[[nodiscard]] bool is_camera_uri(std::string_view uri);
Result<std::unique_ptr<CameraSpectrometer>> open_camera_spectrometer(std::string_view uri,
                                                                     const SpectrometerOpenOptions& options = {});

// ---- Pixel -> nm from a lamp frame ----------------------------------------------------------

struct CameraWavelengthFit {
  spectra::WavelengthCalibration fit;
  std::vector<double> band;   // the lamp band the lines were found in (dark subtracted)
  CameraCalibration updated;  // the input calibration with the fitted coefficients
};

// Sums the lamp frames' band (dark subtracted when given), finds the lines and fits pixel -> nm
// starting from the calibration's coefficients (a rough guess is enough: the fit searches
// max_offset_nm), then returns the calibration with the new coefficients.
Result<CameraWavelengthFit> calibrate_camera_wavelength(std::span<const CameraImage> lamp_frames,
                                                        const CameraCalibration& calibration,
                                                        std::span<const spectra::EmissionLine> lines,
                                                        std::span<const double> dark_band = {},
                                                        const spectra::WavelengthCalibrationOptions& options = {});

}  // namespace ramanbench::instruments
