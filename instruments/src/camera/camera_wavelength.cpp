// Pixel -> nm of a camera spectrometer from a lamp frame: the lamp band summed as for any
// spectrum, then spectra's emission-line fit (peak finding, matching, robust polynomial).
#include <fmt/core.h>

#include "ramanbench/instruments/camera_spectrometer.hpp"

namespace ramanbench::instruments {

Result<CameraWavelengthFit> calibrate_camera_wavelength(std::span<const CameraImage> lamp_frames,
                                                        const CameraCalibration& calibration,
                                                        std::span<const spectra::EmissionLine> lines,
                                                        std::span<const double> dark_band,
                                                        const spectra::WavelengthCalibrationOptions& options) {
  if (calibration.wavelength_coeffs.size() < 2)
    return fail(Errc::invalid_argument,
                "calibrate-camera: the calibration needs a rough [wavelength] coeffs to start from");
  auto band = average_band(lamp_frames, calibration);
  if (!band) return tl::unexpected(band.error());
  if (!dark_band.empty()) {
    if (dark_band.size() != band->size())
      return fail(Errc::invalid_argument,
                  fmt::format("calibrate-camera: dark has {} columns, lamp frames {}", dark_band.size(), band->size()));
    for (std::size_t i = 0; i < band->size(); ++i) (*band)[i] -= dark_band[i];
  }
  std::vector<double> px(band->size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<double>(i);
  const auto initial = spectra::AxisPolynomial::from_raw(calibration.wavelength_coeffs);
  auto fit = spectra::calibrate_wavelength(px, *band, initial, lines, options);
  if (!fit) return tl::unexpected(Error{fit.error().code, "calibrate-camera: " + fit.error().message});
  CameraWavelengthFit out;
  out.fit = *fit;
  out.band = std::move(*band);
  out.updated = calibration;
  out.updated.wavelength_coeffs = fit->axis_to_nm.raw_coefficients();
  return out;
}

}  // namespace ramanbench::instruments
