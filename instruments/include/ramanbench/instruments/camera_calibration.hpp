// The per-camera calibration of a camera spectrometer (TOML, read through spectra's
// config_table so every error names file:line:key): which device and settings, where the
// spectrum band lies on the sensor (with tilt and smile), the pixel -> nm polynomial, the
// response linearisation and the stored dark frames.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

struct CameraBand {
  int rows = 1;       // rows summed per column
  int first_row = 0;  // straight band: rows first_row .. first_row + rows - 1
  // Curved or tilted band: its centre row as a polynomial in column (lowest order first); when
  // set, the band follows it with sub-pixel (linearly interpolated) vertical shifts.
  std::vector<double> centre_row_coeffs;
  // Tilted / curved slit image: a row d rows from the band centre sees column x at
  // x + line_tilt * d + line_smile * d^2 (columns), corrected per row by interpolation.
  double line_tilt = 0;
  double line_smile = 0;

  [[nodiscard]] bool straight() const { return centre_row_coeffs.empty() && line_tilt == 0 && line_smile == 0; }
  [[nodiscard]] double centre_row(double column) const;
};

struct CameraCalibration {
  std::string name = "camera spectrometer";
  std::string device;  // "/dev/video0" or "0"; empty for files
  int width = 0;       // expected frame size; 0 = whatever the first frame has
  int height = 0;
  std::string pixel_format = "YUYV";
  double fps = 0;
  std::optional<double> exposure_us;  // what frames from files were taken with, or the camera setting
  std::optional<double> gain;
  bool flip_horizontal = false;  // wavelength grows to the left on the sensor
  CameraBand band;
  std::vector<double> wavelength_coeffs;  // pixel -> nm, lowest order first (after the flip)
  std::optional<double> excitation_nm;
  std::optional<double> response_gamma;  // linear = max * (value / max)^gamma; absent = qualitative
  std::filesystem::path dark_frames;     // pattern or file, relative to the calibration file
  int dark_frame_count = 8;
  std::filesystem::path source;  // the file it was read from ("" when built in code)
};

Result<CameraCalibration> parse_camera_calibration(std::string_view toml_text, const std::string& source_name,
                                                   const std::filesystem::path& base_dir = {});
Result<CameraCalibration> load_camera_calibration(const std::filesystem::path& path);
// The TOML text parse_camera_calibration reads back to the same values.
std::string format_camera_calibration(const CameraCalibration& calibration);
// Errc::invalid_argument naming the key unless the calibration fits a width x height frame.
Result<void> check_calibration_fits(const CameraCalibration& calibration, int width, int height);

}  // namespace ramanbench::instruments
