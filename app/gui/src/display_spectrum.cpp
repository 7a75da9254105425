// The spectrum in the operator's display unit: px, nm (needs the pixel -> nm calibration) or
// cm⁻¹ (also needs the excitation wavelength). A unit that cannot be computed is disabled
// with its reason, and the plot falls back to one that can.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/gui/operator_ui.hpp"

namespace ramanbench::gui {
namespace {

using spectra::XUnit;

std::string peak_text(double x, XUnit u) {
  switch (u) {
    case XUnit::pixel: return fmt::format("{:.0f}", x);
    case XUnit::wavelength_nm: return fmt::format("{:.2f}", x);
    case XUnit::raman_shift_cm1: return fmt::format("{:.0f}", x);
  }
  return {};
}

}  // namespace

void update_display(UiState& s, const core::UiInputs& in) {
  const auto& sv = in.spectrum;
  const bool has_cal = !sv.wavelength_coeffs.empty();
  const bool has_ex = sv.excitation_nm.has_value() && *sv.excitation_nm > 0;
  for (auto& r : s.unit_reason) r.clear();
  if (sv.unit == XUnit::pixel) {
    if (!has_cal) s.unit_reason[1] = "no wavelength calibration";
    if (!has_cal)
      s.unit_reason[2] = "no wavelength calibration";
    else if (!has_ex)
      s.unit_reason[2] = "no excitation wavelength";
  } else if (!has_ex) {
    s.unit_reason[sv.unit == XUnit::wavelength_nm ? 2 : 1] = "no excitation wavelength";
  }
  if (sv.sequence != 0 && !s.unit_reason[static_cast<int>(s.display_unit)].empty())
    s.display_unit = s.unit_reason[2].empty()   ? XUnit::raman_shift_cm1
                     : s.unit_reason[1].empty() ? XUnit::wavelength_nm
                                                : XUnit::pixel;

  auto& d = s.display;
  d = DisplaySpectrum{};
  d.sequence = sv.sequence;
  d.unit = s.display_unit;
  const XUnit to = s.display_unit;
  const double ex = has_ex ? *sv.excitation_nm : 0;
  auto convert = [&](double v) -> double {  // source unit -> display unit (not for -> pixel)
    double nm = v;
    if (sv.unit == to) return v;
    if (sv.unit == XUnit::pixel)
      nm = spectra::evaluate_polynomial(sv.wavelength_coeffs, v);
    else if (sv.unit == XUnit::raman_shift_cm1)
      nm = spectra::wavelength_nm(v, ex);
    return to == XUnit::wavelength_nm ? nm : spectra::raman_shift_cm1(nm, ex);
  };
  const std::size_t n = std::min(sv.x.size(), sv.y.size());
  d.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.x[i] = to == XUnit::pixel ? static_cast<double>(i) : convert(sv.x[i]);
  auto copy = [&](std::span<const double> v) {
    return v.size() == n ? std::vector<double>(v.begin(), v.end()) : std::vector<double>{};
  };
  d.y = copy(sv.y.first(n));
  d.dark = copy(sv.dark);
  d.baseline = copy(sv.baseline);
  d.corrected = copy(sv.corrected);
  for (const auto& p : in.processing.peaks) {
    double x = p.x;
    if (to == XUnit::pixel && sv.unit != XUnit::pixel) {
      const auto it = std::lower_bound(sv.x.begin(), sv.x.end(), p.x);
      x = static_cast<double>(it - sv.x.begin());
    } else if (to != XUnit::pixel) {
      x = convert(p.x);
    }
    d.peaks.push_back({x, p.y, p.name.empty() ? peak_text(x, to) : peak_text(x, to) + " " + p.name});
  }
  if (to != XUnit::pixel && has_ex)
    for (const auto& b : in.reference_bands)
      d.bands.push_back(
          {to == XUnit::raman_shift_cm1 ? b.shift_cm1 : spectra::wavelength_nm(b.shift_cm1, ex), b.label});
  // The plot wants ascending x (a descending nm calibration or a cm⁻¹ axis from one).
  if (n > 1 && d.x.front() > d.x.back()) {
    for (auto* v : {&d.x, &d.y, &d.dark, &d.baseline, &d.corrected}) std::reverse(v->begin(), v->end());
  }
}

}  // namespace ramanbench::gui
