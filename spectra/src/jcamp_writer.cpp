// JCAMP-DX 5.01 writer: one block with the standard header, the metadata labels, the data as
// AFFN ##XYDATA=(X++(Y..Y)) when x is exactly evenly spaced (else ##XYPOINTS=(XY..XY)) and
// a ##PEAK TABLE when the spectrum has peaks. XFACTOR = YFACTOR = 1 so that every number
// is written exactly.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>

#include "jcamp_detail.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"

namespace ramanbench::spectra {
namespace {

constexpr std::size_t k_max_line = 80;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The spacing that rebuilds every x bit for bit through jcamp::x_at, if there is one.
std::optional<double> exact_spacing(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) return std::nullopt;
  const double delta = (x[n - 1] - x[0]) / static_cast<double>(n - 1);
  if (!std::isfinite(delta) || delta == 0) return std::nullopt;
  for (std::size_t i = 0; i < n; ++i)
    if (!same_bits(jcamp::x_at(x[0], delta, i), x[i])) return std::nullopt;
  return delta;
}

std::string_view x_units(XUnit u) {
  switch (u) {
    case XUnit::raman_shift_cm1: return "1/CM";
    case XUnit::wavelength_nm: return "NANOMETERS";
    case XUnit::pixel: return "PIXELS";
  }
  return "PIXELS";
}

std::string y_units(std::string_view label) {
  std::string lower;
  for (char c : label) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "counts" || lower == "count") return "COUNTS";
  if (lower.empty() || lower == "arbitrary units" || lower == "a.u." || lower == "au" || lower == "arb. units" ||
      lower == "arbitrary")
    return "ARBITRARY UNITS";
  std::string upper = jcamp::sanitize_value(label, 60);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

void label(std::string& out, std::string_view name, std::string_view value) {
  out += fmt::format("##{}={}\n", name, value);
}

// "X Y Y Y ..." lines of at most 80 characters, each starting with the x of its first Y.
void append_xydata(std::string& out, std::span<const double> x, std::span<const double> y) {
  std::size_t i = 0;
  while (i < y.size()) {
    std::string line = jcamp::format_affn(x[i]);
    std::size_t on_line = 0;
    while (i < y.size()) {
      const std::string value = jcamp::format_affn(y[i]);
      if (on_line > 0 && line.size() + 1 + value.size() > k_max_line) break;
      line += ' ';
      line += value;
      ++on_line;
      ++i;
    }
    out += line;
    out += '\n';
  }
}

}  // namespace

std::string format_jcamp(const Spectrum& s) {
  const Metadata& m = s.meta;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const std::span<const double> x(s.x.data(), n);
  const auto delta = exact_spacing(x);
  std::string out;
  out.reserve(256 + n * 24);

  std::string title = jcamp::sanitize_value(!m.title.empty() ? m.title : m.sample, k_max_line - 8);
  label(out, "TITLE", title.empty() ? "Raman spectrum" : title);
  label(out, "JCAMP-DX", "5.01");
  label(out, "DATA TYPE", "RAMAN SPECTRUM");
  label(out, "DATA CLASS", delta ? "XYDATA" : "XYPOINTS");
  jcamp::append_standard_metadata(out, s);
  jcamp::append_private_fields(out, s);

  label(out, "XUNITS", x_units(s.x_unit));
  label(out, "YUNITS", y_units(s.y_label));
  label(out, "XFACTOR", "1");
  label(out, "YFACTOR", "1");
  if (n > 0) {
    const auto [ymin, ymax] = std::minmax_element(s.y.begin(), s.y.begin() + static_cast<std::ptrdiff_t>(n));
    label(out, "FIRSTX", jcamp::format_affn(x.front()));
    label(out, "LASTX", jcamp::format_affn(x.back()));
    if (delta) label(out, "DELTAX", jcamp::format_affn(*delta));
    label(out, "MINY", jcamp::format_affn(*ymin));
    label(out, "MAXY", jcamp::format_affn(*ymax));
    label(out, "FIRSTY", jcamp::format_affn(s.y.front()));
  }
  label(out, "NPOINTS", std::to_string(n));
  if (delta) {
    out += "##XYDATA=(X++(Y..Y))\n";
    append_xydata(out, x, std::span<const double>(s.y.data(), n));
  } else {
    out += "##XYPOINTS=(XY..XY)\n";
    for (std::size_t i = 0; i < n; ++i)
      out += fmt::format("{}, {}\n", jcamp::format_affn(s.x[i]), jcamp::format_affn(s.y[i]));
  }
  if (!s.peaks.empty()) {
    const bool widths = std::any_of(s.peaks.begin(), s.peaks.end(), [](const PeakMark& p) { return p.width != 0; });
    out += widths ? "##PEAK TABLE=(XYW..XYW)\n" : "##PEAK TABLE=(XY..XY)\n";
    for (const PeakMark& p : s.peaks) {
      out += fmt::format("{}, {}", jcamp::format_affn(p.position), jcamp::format_affn(p.height));
      if (widths) out += fmt::format(", {}", jcamp::format_affn(p.width));
      out += '\n';
    }
  }
  out += "##END=\n";
  return out;
}

Result<void> write_jcamp(const std::filesystem::path& path, const Spectrum& s) {
  if (auto v = validate(s, path.string()); !v) return v;
  for (std::size_t i = 0; i < s.peaks.size(); ++i) {
    const PeakMark& p = s.peaks[i];
    if (!std::isfinite(p.position) || !std::isfinite(p.height) || !std::isfinite(p.width))
      return fail(Errc::invalid_argument, fmt::format("{}: peak {} is not finite", path.string(), i));
  }
  return write_file_atomic(path, format_jcamp(s));
}

}  // namespace ramanbench::spectra
