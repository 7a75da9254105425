// JCAMP-DX reader: each block with data becomes a Spectrum. The header labels give the x axis
// (x_i = FIRSTX + i*DELTAX, DELTAX taken as (LASTX-FIRSTX)/(NPOINTS-1) when LASTX is given,
// as the writer assumes) and the factors; the X at the start of every XYDATA line is checked
// against that axis, ##NPOINTS against the count, and the result against validate().
#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "jcamp_detail.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"

namespace ramanbench::spectra {
namespace {

using jcamp::Block;
using jcamp::Ldr;

// Labels that describe the data layout; they are consumed here, not kept as metadata.
constexpr std::array<std::string_view, 21> k_structural = {
    "JCAMPDX", "DATACLASS", "XUNITS", "YUNITS",   "XFACTOR",   "YFACTOR", "FIRSTX",
    "LASTX",   "DELTAX",    "MINX",   "MAXX",     "MINY",      "MAXY",    "FIRSTY",
    "LASTY",   "NPOINTS",   "XYDATA", "XYPOINTS", "PEAKTABLE", "BLOCKS",  "NTUPLES"};

bool structural(std::string_view key) {
  return std::find(k_structural.begin(), k_structural.end(), key) != k_structural.end();
}

struct BlockReader {
  const Block& block;
  std::string_view what;
  std::size_t budget;  // points the file may still hold
  std::map<std::string, const Ldr*> labels{};

  tl::unexpected<Error> error(std::size_t line, std::string_view message) const {
    return fail(Errc::parse_error, fmt::format("{}:{}: {}", what, line, message));
  }

  [[nodiscard]] const Ldr* find(const std::string& key) const {
    const auto it = labels.find(key);
    return it == labels.end() ? nullptr : it->second;
  }

  Result<std::optional<double>> number(const std::string& key) const {
    const Ldr* l = find(key);
    if (!l) return std::optional<double>{};
    const auto v = parse_double(l->value());
    if (!v)
      return error(l->line,
                   fmt::format("##{}= '{}' is not a finite number", l->label, jcamp::sanitize_value(l->value(), 40)));
    return std::optional<double>{*v};
  }

  Result<double> factor(const std::string& key) const {
    auto f = number(key);
    if (!f) return tl::unexpected(f.error());
    if (*f && **f == 0) return error(find(key)->line, fmt::format("##{}= must not be 0", find(key)->label));
    return f->value_or(1.0);
  }

  // The unit, and the factor that brings x into it (micrometres are read as nanometres).
  Result<std::pair<XUnit, double>> x_unit() const {
    const Ldr* l = find("XUNITS");
    if (!l) return error(block.title_line, "the block has no ##XUNITS=");
    const std::string u = jcamp::normalise_label(l->value());
    if (u == "1CM" || u == "CM1" || u == "CM^1" || u == "WAVENUMBERS" || u == "RAMANSHIFT")
      return std::pair{XUnit::raman_shift_cm1, 1.0};
    if (u == "NANOMETERS" || u == "NANOMETRES" || u == "NM") return std::pair{XUnit::wavelength_nm, 1.0};
    if (u == "MICROMETERS" || u == "MICROMETRES" || u == "MICRONS" || u == "UM")
      return std::pair{XUnit::wavelength_nm, 1000.0};
    if (u == "PIXELS" || u == "PIXEL" || u == "CHANNELS" || u == "CHANNEL" || u == "POINTS")
      return std::pair{XUnit::pixel, 1.0};
    return error(l->line, fmt::format("##XUNITS={} is not a Raman x axis (1/CM, NANOMETERS, MICROMETERS or PIXELS)",
                                      jcamp::sanitize_value(l->value(), 40)));
  }

  Result<void> check_npoints(std::size_t n, const Ldr& data) const {
    auto np = number("NPOINTS");
    if (!np) return tl::unexpected(np.error());
    if (*np && **np != static_cast<double>(n))
      return error(find("NPOINTS")->line, fmt::format("##NPOINTS={} but ##{}= (line {}) holds {} points",
                                                      jcamp::format_affn(**np), data.label, data.line, n));
    return {};
  }

  static std::string var_list(const Ldr& l) { return jcamp::normalise_label(l.lines.front().text); }

  Result<void> read_xydata(const Ldr& l, Spectrum& s, double x_factor, double y_factor, double x_scale) {
    if (var_list(l) != "(X++(Y..Y))")
      return error(l.line, fmt::format("##XYDATA={} is not supported (only (X++(Y..Y)))",
                                       jcamp::sanitize_value(l.lines.front().text, 30)));
    auto data = jcamp::decode_xppyy(std::span(l.lines).subspan(1), what, budget);
    if (!data) return tl::unexpected(data.error());
    const std::size_t n = data->y_file.size();
    if (n == 0) return error(l.line, "##XYDATA= holds no values");
    if (auto r = check_npoints(n, l); !r) return r;
    auto first = number("FIRSTX");
    auto last = number("LASTX");
    auto delta = number("DELTAX");
    for (auto* r : {&first, &last, &delta})
      if (!*r) return tl::unexpected(r->error());
    if (!*first) return error(l.line, "##XYDATA= needs ##FIRSTX=");
    double dx = 0;
    if (n > 1) {
      if (*last)
        dx = (**last - **first) / static_cast<double>(n - 1);
      else if (*delta)
        dx = **delta;
      else
        return error(l.line, "##XYDATA= needs ##LASTX= or ##DELTAX=");
    }
    // The X check: each line's X (times XFACTOR) must be the x of its first ordinate, within
    // half a point plus the precision the X was written with.
    for (const jcamp::XLineStart& ls : data->line_starts) {
      const double expected = jcamp::x_at(**first, dx, ls.first_index);
      const double written = ls.x_file * x_factor;
      const double tolerance = 0.5 * std::abs(dx) + ls.x_resolution * std::abs(x_factor) +
                               1e-9 * std::max(std::abs(expected), std::abs(written));
      if (!(std::abs(written - expected) <= tolerance))
        return error(ls.line, fmt::format("X check failed: the line starts at X={} but point {} is at x={} by "
                                          "##FIRSTX/##LASTX/##NPOINTS (values lost or added?)",
                                          jcamp::format_affn(written), ls.first_index, jcamp::format_affn(expected)));
    }
    s.x.resize(n);
    s.y.resize(n);
    std::size_t line_index = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (line_index + 1 < data->line_starts.size() && data->line_starts[line_index + 1].first_index <= i)
        ++line_index;
      s.x[i] = x_scale == 1.0 ? jcamp::x_at(**first, dx, i) : jcamp::x_at(**first, dx, i) * x_scale;
      s.y[i] = data->y_file[i] * y_factor;
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        return error(data->line_starts[line_index].line,
                     fmt::format("point {} is not finite after applying the factors", i));
    }
    return {};
  }

  // An (XY..XY) or (XYW..XYW) table: `arity` numbers per entry.
  Result<jcamp::AffnTable> table(const Ldr& l, std::size_t arity) const {
    auto t = jcamp::decode_affn_table(std::span(l.lines).subspan(1), what, budget * arity);
    if (!t) return tl::unexpected(t.error());
    if (t->values.empty()) return error(l.line, fmt::format("##{}= holds no values", l.label));
    if (t->values.size() % arity != 0)
      return error(t->lines.back(), fmt::format("##{}= needs {} numbers per entry, but holds {} numbers", l.label,
                                                arity, t->values.size()));
    return t;
  }

  Result<void> read_xypoints(const Ldr& l, Spectrum& s, double x_factor, double y_factor, double x_scale) {
    if (var_list(l) != "(XY..XY)")
      return error(l.line, fmt::format("##XYPOINTS={} is not supported (only (XY..XY))",
                                       jcamp::sanitize_value(l.lines.front().text, 30)));
    auto t = table(l, 2);
    if (!t) return tl::unexpected(t.error());
    const std::size_t n = t->values.size() / 2;
    if (auto r = check_npoints(n, l); !r) return r;
    for (std::size_t i = 0; i < n; ++i) {
      s.x.push_back(t->values[2 * i] * x_factor * x_scale);
      s.y.push_back(t->values[2 * i + 1] * y_factor);
      if (!std::isfinite(s.x.back()) || !std::isfinite(s.y.back()))
        return error(t->lines[2 * i], fmt::format("point {} is not finite after applying the factors", i));
    }
    return {};
  }

  Result<void> read_peaks(const Ldr& l, Spectrum& s, double x_factor, double y_factor, double x_scale) {
    const std::string v = var_list(l);
    const std::size_t arity = v == "(XY..XY)" ? 2 : v == "(XYW..XYW)" ? 3 : 0;
    if (arity == 0)
      return error(l.line, fmt::format("##PEAK TABLE={} is not supported (only (XY..XY) and (XYW..XYW))",
                                       jcamp::sanitize_value(l.lines.front().text, 30)));
    auto t = table(l, arity);
    if (!t) return tl::unexpected(t.error());
    for (std::size_t i = 0; i < t->values.size(); i += arity) {
      const double w = arity == 3 ? t->values[i + 2] * x_factor * x_scale : 0.0;
      s.peaks.push_back({t->values[i] * x_factor * x_scale, t->values[i + 1] * y_factor, w});
      const PeakMark& p = s.peaks.back();
      if (!std::isfinite(p.position) || !std::isfinite(p.height) || !std::isfinite(p.width))
        return error(t->lines[i], fmt::format("peak {} is not finite after applying the factors", i / arity));
    }
    return {};
  }

  Result<void> read_metadata(Spectrum& s, XUnit axis_unit) const {
    if (const Ldr* y = find("YUNITS")) {
      const std::string u = jcamp::normalise_label(y->value());
      s.y_label = u == "COUNTS" ? "counts" : u == "ARBITRARYUNITS" ? "arbitrary units" : y->value();
    }
    std::vector<std::pair<Field, std::size_t>> own;
    for (const Ldr& l : block.ldrs) {
      auto f = jcamp::decode_private_field(l, what);
      if (!f) return tl::unexpected(f.error());
      if (*f) own.emplace_back(std::move(**f), l.line);
    }
    if (own.empty()) {
      for (const Ldr& l : block.ldrs)
        if (!structural(l.key)) jcamp::apply_foreign_label(s, l);
      return {};
    }
    // Our own file: the private labels alone give the metadata.
    for (const auto& [field, line] : own)
      if (auto r = apply_field(s, field.first, field.second); !r) return error(line, r.error().message);
    if (s.x_unit != axis_unit)
      return error(find("XUNITS")->line,
                   fmt::format("##XUNITS= contradicts ##{} x_unit={}", jcamp::k_private_prefix, to_string(s.x_unit)));
    return {};
  }

  Result<std::optional<Spectrum>> read() {
    for (const Ldr& l : block.ldrs) {
      if (!structural(l.key)) continue;
      if (const Ldr* seen = find(l.key))
        return error(l.line, fmt::format("second ##{}= in the block (the first is at line {})", l.label, seen->line));
      labels[l.key] = &l;
    }
    if (const Ldr* nt = find("NTUPLES")) return error(nt->line, "##NTUPLES= is not supported");
    auto blocks = number("BLOCKS");
    if (!blocks) return tl::unexpected(blocks.error());
    if (*blocks && **blocks != static_cast<double>(block.nested_blocks))
      return error(find("BLOCKS")->line, fmt::format("##BLOCKS={} but {} blocks follow inside this one",
                                                     jcamp::format_affn(**blocks), block.nested_blocks));
    const Ldr* xy = find("XYDATA");
    const Ldr* pts = find("XYPOINTS");
    const Ldr* peaks = find("PEAKTABLE");
    if (!xy && !pts && !peaks) {
      for (const char* key : {"NPOINTS", "FIRSTX", "LASTX", "DELTAX"})
        if (const Ldr* l = find(key))
          return error(l->line,
                       fmt::format("##{}= but the block has no ##XYDATA=, ##XYPOINTS= or ##PEAK TABLE=", l->label));
      return std::optional<Spectrum>{};
    }
    if (xy && pts)
      return error(pts->line, fmt::format("both ##XYDATA= (line {}) and ##XYPOINTS= in one block", xy->line));
    auto unit = x_unit();
    auto xf = factor("XFACTOR");
    auto yf = factor("YFACTOR");
    if (!unit) return tl::unexpected(unit.error());
    if (!xf) return tl::unexpected(xf.error());
    if (!yf) return tl::unexpected(yf.error());
    Spectrum s;
    s.x_unit = unit->first;
    const double scale = unit->second;
    if (xy) {
      if (auto r = read_xydata(*xy, s, *xf, *yf, scale); !r) return tl::unexpected(r.error());
    } else if (pts) {
      if (auto r = read_xypoints(*pts, s, *xf, *yf, scale); !r) return tl::unexpected(r.error());
    }
    if (peaks) {
      if (auto r = read_peaks(*peaks, s, *xf, *yf, scale); !r) return tl::unexpected(r.error());
      if (!xy && !pts) {  // a peak table alone is the data: a stick spectrum
        for (const PeakMark& p : s.peaks) {
          s.x.push_back(p.position);
          s.y.push_back(p.height);
        }
        if (auto r = check_npoints(s.x.size(), *peaks); !r) return tl::unexpected(r.error());
      }
    }
    if (auto r = read_metadata(s, unit->first); !r) return tl::unexpected(r.error());
    const Ldr* data = xy ? xy : pts ? pts : peaks;
    if (auto v = validate(s, fmt::format("{}:{}", what, data->line)); !v)
      return fail(Errc::parse_error, v.error().message);
    return std::optional<Spectrum>{std::move(s)};
  }
};

}  // namespace

Result<std::vector<Spectrum>> parse_jcamp(std::string_view text, std::string_view what) {
  auto blocks = jcamp::split_blocks(text, what);
  if (!blocks) return tl::unexpected(blocks.error());
  std::vector<Spectrum> out;
  std::size_t budget = k_jcamp_max_points;
  for (const Block& b : *blocks) {
    BlockReader reader{b, what, budget};
    auto s = reader.read();
    if (!s) return tl::unexpected(s.error());
    if (!*s) continue;
    budget -= std::min(budget, (*s)->size());
    out.push_back(std::move(**s));
  }
  if (out.empty())
    return fail(Errc::parse_error, fmt::format("{}:{}: no block holds spectral data (##XYDATA=, ##XYPOINTS= or "
                                               "##PEAK TABLE= is missing)",
                                               what, blocks->front().title_line));
  return out;
}

Result<std::vector<Spectrum>> read_jcamp(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_jcamp(*text, path.string());
}

}  // namespace ramanbench::spectra
