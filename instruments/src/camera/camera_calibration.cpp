// Reading and writing the camera calibration TOML (assets/devices/camera-*.toml shows every key).
#include "ramanbench/instruments/camera_calibration.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/config_table.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::instruments {
namespace {

std::string number_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", v[i]);
  return s + "]";
}

}  // namespace

double CameraBand::centre_row(double column) const {
  if (centre_row_coeffs.empty()) return first_row + (rows - 1) / 2.0;
  return spectra::evaluate_polynomial(centre_row_coeffs, column);
}

Result<CameraCalibration> parse_camera_calibration(std::string_view text, const std::string& source_name,
                                                   const std::filesystem::path& base_dir) {
  auto doc = ConfigDocument::parse(text, source_name);
  if (!doc) return tl::unexpected(doc.error());
  const auto root = (*doc)->root();
  if (auto r = root.allow_only({"device", "band", "wavelength", "response", "dark"}); !r)
    return tl::unexpected(r.error());
  CameraCalibration c;
  c.source = source_name;

  auto dev = root.table("device");
  if (!dev) return tl::unexpected(dev.error());
  if (*dev) {
    const auto& t = **dev;
    if (auto r = t.allow_only(
            {"name", "device", "width", "height", "pixel_format", "fps", "exposure_us", "gain", "flip_horizontal"});
        !r)
      return tl::unexpected(r.error());
    auto name = t.string_or("name", c.name);
    if (!name) return tl::unexpected(name.error());
    c.name = *name;
    auto device = t.string_or("device", "");
    if (!device) return tl::unexpected(device.error());
    c.device = *device;
    for (auto [key, out] : {std::pair{"width", &c.width}, std::pair{"height", &c.height}}) {
      auto v = t.integer_or(key, 0);
      if (!v) return tl::unexpected(v.error());
      if (*v < 0 || *v > 65535) return tl::unexpected(t.error_at(key, "must be 0 ... 65535 pixels"));
      *out = static_cast<int>(*v);
    }
    auto pf = t.string_or("pixel_format", c.pixel_format);
    if (!pf) return tl::unexpected(pf.error());
    if (!pf->empty() && pf->size() != 4)
      return tl::unexpected(t.error_at("pixel_format", "must be a FOURCC such as \"YUYV\" or \"MJPG\""));
    c.pixel_format = *pf;
    auto fps = t.number_or("fps", 0);
    if (!fps) return tl::unexpected(fps.error());
    if (*fps < 0) return tl::unexpected(t.error_at("fps", "must be >= 0"));
    c.fps = *fps;
    auto exp = t.number("exposure_us");
    if (!exp) return tl::unexpected(exp.error());
    if (*exp && **exp <= 0) return tl::unexpected(t.error_at("exposure_us", "must be > 0 microseconds"));
    c.exposure_us = *exp;
    auto gain = t.number("gain");
    if (!gain) return tl::unexpected(gain.error());
    c.gain = *gain;
    auto flip = t.boolean_or("flip_horizontal", false);
    if (!flip) return tl::unexpected(flip.error());
    c.flip_horizontal = *flip;
  }

  auto band = root.table("band");
  if (!band) return tl::unexpected(band.error());
  if (!*band) return tl::unexpected(root.error_at("", "missing [band] (rows, and first_row or centre_row_coeffs)"));
  {
    const auto& t = **band;
    if (auto r = t.allow_only({"rows", "first_row", "centre_row_coeffs", "line_tilt", "line_smile"}); !r)
      return tl::unexpected(r.error());
    auto rows = t.integer("rows");
    if (!rows) return tl::unexpected(rows.error());
    if (!*rows) return tl::unexpected(t.error_at("", "key 'rows' is required (rows summed per column)"));
    if (**rows < 1 || **rows > 4096) return tl::unexpected(t.error_at("rows", "must be 1 ... 4096"));
    c.band.rows = static_cast<int>(**rows);
    auto first = t.integer("first_row");
    if (!first) return tl::unexpected(first.error());
    auto centre = t.number_array("centre_row_coeffs");
    if (!centre) return tl::unexpected(centre.error());
    if (!*first && !*centre)
      return tl::unexpected(t.error_at("", "needs first_row (a straight band) or centre_row_coeffs (a curved one)"));
    if (*first && *centre)
      return tl::unexpected(t.error_at("centre_row_coeffs", "give first_row or centre_row_coeffs, not both"));
    if (*first) {
      if (**first < 0) return tl::unexpected(t.error_at("first_row", "must be >= 0"));
      c.band.first_row = static_cast<int>(**first);
    } else {
      if ((*centre)->empty() || (*centre)->size() > 6)
        return tl::unexpected(t.error_at("centre_row_coeffs", "needs 1 ... 6 coefficients (lowest order first)"));
      c.band.centre_row_coeffs = **centre;
    }
    auto tilt = t.number_or("line_tilt", 0);
    if (!tilt) return tl::unexpected(tilt.error());
    auto smile = t.number_or("line_smile", 0);
    if (!smile) return tl::unexpected(smile.error());
    if (std::fabs(*tilt) > 1) return tl::unexpected(t.error_at("line_tilt", "must be within -1 ... 1 columns per row"));
    if (std::fabs(*smile) > 0.1)
      return tl::unexpected(t.error_at("line_smile", "must be within -0.1 ... 0.1 columns per row^2"));
    c.band.line_tilt = *tilt;
    c.band.line_smile = *smile;
  }

  auto wl = root.table("wavelength");
  if (!wl) return tl::unexpected(wl.error());
  if (!*wl) return tl::unexpected(root.error_at("", "missing [wavelength] (coeffs = pixel -> nm, lowest order first)"));
  {
    const auto& t = **wl;
    if (auto r = t.allow_only({"coeffs", "excitation_nm"}); !r) return tl::unexpected(r.error());
    auto coeffs = t.number_array("coeffs");
    if (!coeffs) return tl::unexpected(coeffs.error());
    if (!*coeffs || (*coeffs)->size() < 2 || (*coeffs)->size() > 6)
      return tl::unexpected(
          t.error_at(*coeffs ? "coeffs" : "", "coeffs needs 2 ... 6 numbers (pixel -> nm, lowest order first)"));
    if ((**coeffs)[1] == 0) return tl::unexpected(t.error_at("coeffs", "the linear term is 0: no dispersion"));
    c.wavelength_coeffs = **coeffs;
    auto ex = t.number("excitation_nm");
    if (!ex) return tl::unexpected(ex.error());
    if (*ex && (**ex < 200 || **ex > 2000))
      return tl::unexpected(t.error_at("excitation_nm", "must be 200 ... 2000 nm"));
    c.excitation_nm = *ex;
  }

  auto resp = root.table("response");
  if (!resp) return tl::unexpected(resp.error());
  if (*resp) {
    const auto& t = **resp;
    if (auto r = t.allow_only({"gamma"}); !r) return tl::unexpected(r.error());
    auto g = t.number("gamma");
    if (!g) return tl::unexpected(g.error());
    if (*g && (**g < 0.2 || **g > 5)) return tl::unexpected(t.error_at("gamma", "must be 0.2 ... 5"));
    c.response_gamma = *g;
  }

  auto dark = root.table("dark");
  if (!dark) return tl::unexpected(dark.error());
  if (*dark) {
    const auto& t = **dark;
    if (auto r = t.allow_only({"frames", "count"}); !r) return tl::unexpected(r.error());
    auto frames = t.required_string("frames");
    if (!frames) return tl::unexpected(frames.error());
    const std::filesystem::path fp(*frames);
    c.dark_frames = fp.is_absolute() || base_dir.empty() ? fp : base_dir / fp;
    auto count = t.integer_or("count", 8);
    if (!count) return tl::unexpected(count.error());
    if (*count < 1 || *count > 1000) return tl::unexpected(t.error_at("count", "must be 1 ... 1000 frames"));
    c.dark_frame_count = static_cast<int>(*count);
  }
  return c;
}

Result<CameraCalibration> load_camera_calibration(const std::filesystem::path& path) {
  auto doc = ConfigDocument::load(path);  // for the file errors (missing, unreadable) it gives
  if (!doc) return tl::unexpected(doc.error());
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_camera_calibration(*text, path.string(), path.parent_path());
}

std::string format_camera_calibration(const CameraCalibration& c) {
  std::string s =
      "# Camera spectrometer calibration (ramanbench). Band rows, tilt/smile and pixel -> nm.\n\n[device]\n";
  s += fmt::format("name = \"{}\"\n", c.name);
  if (!c.device.empty()) s += fmt::format("device = \"{}\"\n", c.device);
  if (c.width > 0) s += fmt::format("width = {}\n", c.width);
  if (c.height > 0) s += fmt::format("height = {}\n", c.height);
  if (!c.pixel_format.empty()) s += fmt::format("pixel_format = \"{}\"\n", c.pixel_format);
  if (c.fps > 0) s += fmt::format("fps = {}\n", c.fps);
  if (c.exposure_us) s += fmt::format("exposure_us = {}\n", *c.exposure_us);
  if (c.gain) s += fmt::format("gain = {}\n", *c.gain);
  s += fmt::format("flip_horizontal = {}\n\n[band]\nrows = {}\n", c.flip_horizontal, c.band.rows);
  if (c.band.centre_row_coeffs.empty())
    s += fmt::format("first_row = {}\n", c.band.first_row);
  else
    s += fmt::format("centre_row_coeffs = {}\n", number_list(c.band.centre_row_coeffs));
  s += fmt::format("line_tilt = {}\nline_smile = {}\n\n[wavelength]\ncoeffs = {}\n", c.band.line_tilt,
                   c.band.line_smile, number_list(c.wavelength_coeffs));
  if (c.excitation_nm) s += fmt::format("excitation_nm = {}\n", *c.excitation_nm);
  if (c.response_gamma) s += fmt::format("\n[response]\ngamma = {}\n", *c.response_gamma);
  if (!c.dark_frames.empty())
    s += fmt::format("\n[dark]\nframes = \"{}\"\ncount = {}\n", c.dark_frames.generic_string(), c.dark_frame_count);
  return s;
}

Result<void> check_calibration_fits(const CameraCalibration& c, int width, int height) {
  const std::string where = c.source.empty() ? std::string("calibration") : c.source.string();
  if ((c.width > 0 && c.width != width) || (c.height > 0 && c.height != height))
    return fail(Errc::invalid_argument,
                fmt::format("{}: frame is {}x{}, calibration expects {}x{} (device.width, device.height)", where, width,
                            height, c.width, c.height));
  const double half = (c.band.rows - 1) / 2.0;
  const int step = std::max(1, width / 64);
  for (int x = 0; x < width; x += step) {
    const double centre = c.band.centre_row(x);
    if (centre - half < 0 || centre + half > height - 1)
      return fail(Errc::invalid_argument,
                  fmt::format("{}: key 'band': the band (rows {:.1f} ... {:.1f} at column {}) leaves the {}-row frame",
                              where, centre - half, centre + half, x, height));
  }
  return {};
}

}  // namespace ramanbench::instruments
