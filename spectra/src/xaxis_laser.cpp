// Laser zeroing: the effective excitation wavelength from a reference band (silicon 520.45
// cm-1) measured on a neon-calibrated wavelength axis, and the complete axis -> shift mapping.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/xaxis_calibration.hpp"
#include "xaxis_peaks.hpp"

namespace ramanbench::spectra {

Result<LaserCalibration> calibrate_laser_wavelength(std::span<const double> wavelength_nm,
                                                    std::span<const double> counts, double nominal_laser_nm,
                                                    const ReferenceStandard& standard,
                                                    const LaserCalibrationOptions& options) {
  if (wavelength_nm.size() != counts.size() || wavelength_nm.size() < 8)
    return fail(Errc::invalid_argument, fmt::format("counts: {} values for a wavelength axis of {} (need >= 8)",
                                                    counts.size(), wavelength_nm.size()));
  if (!(nominal_laser_nm > 100 && nominal_laser_nm < 3000))
    return fail(Errc::invalid_argument,
                fmt::format("nominal_laser_nm: {} is not a laser wavelength", nominal_laser_nm));
  if (standard.bands.empty()) return fail(Errc::invalid_argument, "standard: has no bands");
  if (!(options.search_half_width_cm1 > 0)) return fail(Errc::invalid_argument, "search_half_width_cm1: must be > 0");
  const double ref = standard.primary_band().shift_cm1;

  // Search on the nominal shift axis: the laser error moves the band by a few cm-1 at most.
  std::vector<double> shift(wavelength_nm.size());
  for (std::size_t i = 0; i < shift.size(); ++i) shift[i] = raman_shift_cm1(wavelength_nm[i], nominal_laser_nm);
  xcal_detail::PeakLocatorOptions po;
  po.min_snr = options.min_snr;
  const xcal_detail::LocatedPeak* best = nullptr;
  const auto peaks = xcal_detail::locate_peaks(shift, counts, po);
  for (const auto& p : peaks) {
    if (std::fabs(p.position - ref) > options.search_half_width_cm1) continue;
    if (!best || p.prominence > best->prominence) best = &p;
  }
  if (!best)
    return fail(Errc::invalid_argument,
                fmt::format("standard: no '{}' band above SNR {} within {} cm-1 of {} cm-1 on the nominal {} nm axis",
                            standard.name, options.min_snr, options.search_half_width_cm1, ref, nominal_laser_nm));
  LaserCalibration out;
  out.nominal_laser_nm = nominal_laser_nm;
  out.reference_shift_cm1 = ref;
  out.band_nm = xcal_detail::interpolate_at(wavelength_nm, best->index);
  out.nominal_error_cm1 = raman_shift_cm1(out.band_nm, nominal_laser_nm) - ref;
  // shift = 1e7/laser - 1e7/band  =>  laser = 1e7 / (1e7/band + shift)
  out.laser_nm = 1e7 / (1e7 / out.band_nm + ref);
  return out;
}

Result<Spectrum> apply_x_calibration(const Spectrum& s, const XAxisCalibration& cal) {
  if (auto ok = validate(s, "spectrum"); !ok) return tl::unexpected(ok.error());
  if (!(cal.laser_nm > 0)) return fail(Errc::invalid_argument, "laser_nm: the calibration has no laser wavelength");
  std::vector<double> u;
  u.reserve(s.size());
  if (cal.axis_unit == XUnit::pixel) {
    if (s.x_unit != XUnit::pixel)
      return fail(
          Errc::invalid_argument,
          fmt::format("spectrum: the calibration maps pixels but the spectrum axis is {}", to_string(s.x_unit)));
    u = s.x;
  } else if (cal.axis_unit == XUnit::wavelength_nm) {
    if (s.x_unit == XUnit::wavelength_nm) {
      u = s.x;
    } else if (s.x_unit == XUnit::raman_shift_cm1) {
      if (!(cal.nominal_laser_nm > 0))
        return fail(Errc::invalid_argument, "nominal_laser_nm: needed to turn an instrument shift axis into nm");
      u = rough_wavelength_axis(s.x, cal.nominal_laser_nm);
    } else {
      return fail(Errc::invalid_argument, "spectrum: a rough-wavelength calibration cannot re-axis a pixel spectrum");
    }
  } else {
    return fail(Errc::invalid_argument, "axis_unit: must be pixel or wavelength_nm");
  }
  if (auto ok = check_monotonic_axis(cal.axis_to_nm, u, "axis_to_nm"); !ok) return tl::unexpected(ok.error());
  Spectrum out = s;
  for (std::size_t i = 0; i < u.size(); ++i) out.x[i] = raman_shift_cm1(cal.axis_to_nm(u[i]), cal.laser_nm);
  out.x_unit = XUnit::raman_shift_cm1;
  out.meta.excitation_nm = cal.laser_nm;
  if (cal.axis_unit == XUnit::pixel) out.meta.wavelength_coeffs = cal.axis_to_nm.raw_coefficients();
  out.meta.processing.push_back(
      fmt::format("x_calibration(order={}, laser_nm={:.4f})", cal.axis_to_nm.order(), cal.laser_nm));
  return out;
}

}  // namespace ramanbench::spectra
