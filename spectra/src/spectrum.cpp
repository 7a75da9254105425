// Axis units, conversions and invariants of Spectrum.
#include "ramanbench/spectra/spectrum.hpp"

#include <cctype>
#include <cmath>
#include <ctime>
#include <fmt/format.h>

namespace ramanbench::spectra {

std::string_view to_string(XUnit unit) {
  switch (unit) {
    case XUnit::pixel: return "pixel";
    case XUnit::wavelength_nm: return "nm";
    case XUnit::raman_shift_cm1: return "cm-1";
  }
  return "pixel";
}

std::optional<XUnit> parse_x_unit(std::string_view text) {
  std::string t;
  for (char c : text) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "pixel" || t == "pixels" || t == "px" || t == "index") return XUnit::pixel;
  if (t == "nm" || t == "nanometers" || t == "nanometres" || t == "wavelength") return XUnit::wavelength_nm;
  if (t == "cm-1" || t == "1/cm" || t == "cm^-1" || t == "cm⁻¹" || t == "wavenumber" || t == "wavenumbers" ||
      t == "raman shift" || t == "raman_shift")
    return XUnit::raman_shift_cm1;
  return std::nullopt;
}

double raman_shift_cm1(double wavelength_nm, double excitation_nm) { return 1e7 / excitation_nm - 1e7 / wavelength_nm; }

double wavelength_nm(double raman_shift_cm1, double excitation_nm) {
  return 1e7 / (1e7 / excitation_nm - raman_shift_cm1);
}

double evaluate_polynomial(std::span<const double> coeffs, double x) {
  double acc = 0;
  for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) acc = acc * x + *it;
  return acc;
}

Result<void> validate(const Spectrum& s, std::string_view what) {
  if (s.y.empty()) return fail(Errc::invalid_argument, fmt::format("{}: spectrum has no points", what));
  if (s.x.size() != s.y.size())
    return fail(Errc::invalid_argument, fmt::format("{}: x has {} points but y has {}", what, s.x.size(), s.y.size()));
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
      return fail(Errc::invalid_argument,
                  fmt::format("{}: point {} is not finite (x={}, y={})", what, i, s.x[i], s.y[i]));
  }
  if (s.x.size() > 1) {
    const bool ascending = s.x[1] > s.x[0];
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      if (ascending ? !(s.x[i] > s.x[i - 1]) : !(s.x[i] < s.x[i - 1]))
        return fail(Errc::invalid_argument, fmt::format("{}: x is not strictly monotonic at point {} ({} after {})",
                                                        what, i, s.x[i], s.x[i - 1]));
    }
  }
  return {};
}

Result<Spectrum> convert_x(const Spectrum& s, XUnit target) {
  if (s.x_unit == target) return s;
  Spectrum out = s;
  out.x_unit = target;
  const auto need_excitation = [&]() -> Result<double> {
    if (!s.meta.excitation_nm || !(*s.meta.excitation_nm > 0))
      return fail(Errc::invalid_argument, "converting between nm and cm-1 needs the excitation wavelength");
    return *s.meta.excitation_nm;
  };
  if (target == XUnit::pixel) {
    for (std::size_t i = 0; i < out.x.size(); ++i) out.x[i] = static_cast<double>(i);
    return out;
  }
  if (s.x_unit == XUnit::pixel) {
    if (s.meta.wavelength_coeffs.empty())
      return fail(Errc::invalid_argument, "converting pixels needs wavelength coefficients");
    for (auto& v : out.x) v = evaluate_polynomial(s.meta.wavelength_coeffs, v);
    if (target == XUnit::wavelength_nm) return out;
    auto ex = need_excitation();
    if (!ex) return tl::unexpected(ex.error());
    for (auto& v : out.x) v = raman_shift_cm1(v, *ex);
    return out;
  }
  auto ex = need_excitation();
  if (!ex) return tl::unexpected(ex.error());
  if (target == XUnit::raman_shift_cm1) {
    for (auto& v : out.x) v = raman_shift_cm1(v, *ex);
  } else {
    for (auto& v : out.x) v = wavelength_nm(v, *ex);
  }
  return out;
}

std::string utc_now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const auto secs = std::chrono::floor<std::chrono::seconds>(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - secs).count();
  const std::time_t t = std::chrono::system_clock::to_time_t(secs);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

}  // namespace ramanbench::spectra
