// Interface-level helpers: the wavelength axis and the frame -> Spectrum conversion.
#include <cmath>
#include <cstdio>

#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::instruments {

std::vector<double> Spectrometer::wavelengths_nm() const {
  std::vector<double> x(pixel_count());
  const auto& c = wavelength_coeffs();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = spectra::evaluate_polynomial(c, static_cast<double>(i));
  return x;
}

spectra::Spectrum to_spectrum(const Spectrometer& device, const SpectrumFrame& frame, std::string_view sample) {
  spectra::Spectrum s;
  s.x = device.wavelengths_nm();
  s.y = frame.counts;
  s.x.resize(s.y.size());
  s.x_unit = spectra::XUnit::wavelength_nm;
  s.y_label = "counts";
  auto& m = s.meta;
  const auto& id = device.identity();
  m.title = id.model + " " + id.serial;
  m.sample = std::string(sample);
  m.instrument_model = id.model;
  m.instrument_serial = id.serial;
  m.integration_time = spectra::Milliseconds(static_cast<double>(frame.integration.count()) / 1000.0);
  m.accumulations = frame.averaged;
  m.excitation_nm = device.excitation_nm();
  m.timestamp_utc = frame.timestamp_utc;
  m.processing = frame.processing;
  m.wavelength_coeffs = device.wavelength_coeffs();
  m.extra["firmware"] = id.firmware;
  m.extra["vendor"] = id.vendor;
  m.extra["usb_id"] = [&] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x:%04x", id.vendor_id, id.product_id);
    return std::string(buf);
  }();
  m.extra["saturated_pixels"] = std::to_string(frame.saturated_pixels);
  m.extra["settings_generation"] = std::to_string(frame.settings_generation);
  if (auto sat = device.saturation_counts()) m.extra["saturation_counts"] = std::to_string(static_cast<long>(*sat));
  for (const auto& [key, value] : device.settings_metadata()) m.extra[key] = value;
  return s;
}

}  // namespace ramanbench::instruments
