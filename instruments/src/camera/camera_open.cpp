// The camera URIs: camera://0 and camera:///dev/video0 (V4L2), camera-file://PATTERN_OR_VIDEO
// (image sequences, single images, video files) and sim:camera (the simulated camera), each
// with ?calibration=FILE; errors name the URI and the key.
#include <charconv>
#include <cstdlib>
#include <fmt/core.h>
#include <map>

#include "camera/camera_sim.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/instruments/camera_spectrometer.hpp"
#include "ramanbench/instruments/usb_uri.hpp"

namespace ramanbench::instruments {
namespace {

struct CameraUri {
  enum class Kind { v4l2, file, sim } kind = Kind::v4l2;
  std::string target;  // device index/path, file pattern, or "camera"
  std::map<std::string, std::string> query;
};

// Percent signs stay as they are: they are the printf pattern of an image sequence.
Result<CameraUri> parse_camera_uri(std::string_view uri, std::initializer_list<std::string_view> known) {
  CameraUri out;
  std::string_view rest;
  if (uri.starts_with("camera://")) {
    rest = uri.substr(9);
  } else if (uri.starts_with("camera-file://")) {
    out.kind = CameraUri::Kind::file;
    rest = uri.substr(14);
  } else if (uri.starts_with("sim:camera")) {
    out.kind = CameraUri::Kind::sim;
    rest = uri.substr(4);
  } else {
    return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': not a camera URI");
  }
  const auto q = rest.find('?');
  out.target = std::string(rest.substr(0, q));
  if (out.kind == CameraUri::Kind::sim && out.target != "camera")
    return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': expected sim:camera");
  if (out.target.empty())
    return fail(Errc::invalid_argument,
                "uri '" + std::string(uri) + "': missing " +
                    (out.kind == CameraUri::Kind::file ? "file or pattern" : "device index or path"));
  if (q != std::string_view::npos) {
    std::string_view items = rest.substr(q + 1);
    while (!items.empty()) {
      const auto amp = items.find('&');
      const auto item = items.substr(0, amp);
      items = amp == std::string_view::npos ? std::string_view{} : items.substr(amp + 1);
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0)
        return fail(Errc::invalid_argument,
                    "uri '" + std::string(uri) + "': query item '" + std::string(item) + "' is not KEY=VALUE");
      const auto key = item.substr(0, eq);
      bool ok = false;
      std::string list;
      for (auto k : known) {
        ok = ok || k == key;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!ok)
        return fail(Errc::invalid_argument,
                    "uri '" + std::string(uri) + "': unknown key '" + std::string(key) + "' (" + list + ")");
      out.query[std::string(key)] = std::string(item.substr(eq + 1));
    }
  }
  return out;
}

Result<double> number_param(const CameraUri& u, const std::string& key, std::string_view uri) {
  const auto& v = u.query.at(key);
  double x = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc{} || p != v.data() + v.size() || !(x > 0))
    return fail(Errc::invalid_argument,
                "uri '" + std::string(uri) + "': key '" + key + "': '" + v + "' is not a positive number");
  return x;
}

Result<CameraCalibration> calibration_of(const CameraUri& u, std::string_view uri) {
  auto it = u.query.find("calibration");
  if (it == u.query.end())
    return fail(Errc::invalid_argument, "uri '" + std::string(uri) +
                                            "': missing ?calibration=FILE (band rows and pixel -> nm of this camera; "
                                            "see assets/devices/camera-example.toml)");
  return load_camera_calibration(it->second);
}

}  // namespace

bool is_camera_uri(std::string_view uri) {
  return uri.starts_with("camera://") || uri.starts_with("camera-file://") || uri == "sim:camera" ||
         uri.starts_with("sim:camera?");
}

Result<std::unique_ptr<CameraSpectrometer>> open_camera_spectrometer(std::string_view text,
                                                                     const SpectrometerOpenOptions& options) {
  const bool sim = text.starts_with("sim:");
  auto u = sim ? parse_camera_uri(text, {"sample", "laser", "seed", "lamp", "calibration"})
               : parse_camera_uri(text, {"calibration", "exposure_us", "gain", "loop"});
  if (!u) return tl::unexpected(u.error());

  if (u->kind == CameraUri::Kind::sim) {
    SimCameraScene scene;
    const auto sample_name = u->query.count("sample") ? u->query.at("sample") : std::string("polystyrene");
    auto sample = find_sample(sample_name);
    if (!sample)
      return fail(Errc::not_found, "uri '" + std::string(text) + "': unknown sample '" + sample_name +
                                       "' (polystyrene, cyclohexane, silicon, rb-film, none)");
    scene.sample = *sample;
    LaserIllumination ill{true, 100, 785};
    if (u->query.count("laser")) {
      auto spec = parse_laser_spec(u->query.at("laser"));
      if (!spec)
        return tl::unexpected(Error{spec.error().code, "uri '" + std::string(text) + "': " + spec.error().message});
      ill = {spec->emitting, spec->power_mw, spec->wavelength_nm};
    }
    scene.laser = options.laser ? options.laser : LaserIlluminationFn([ill] { return ill; });
    if (u->query.count("lamp")) {
      if (u->query.at("lamp") != "neon")
        return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': key 'lamp': only 'neon' is simulated");
      auto lines = spectra::load_emission_lines(base::assets_dir() / "calibration/neon_lines_nist.csv");
      if (!lines) return tl::unexpected(lines.error());
      scene.lamp = *lines;
    }
    std::uint64_t seed = 1;
    if (u->query.count("seed")) {
      const auto& s = u->query.at("seed");
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), seed);
      if (ec != std::errc{} || p != s.data() + s.size())
        return fail(Errc::invalid_argument,
                    "uri '" + std::string(text) + "': key 'seed': '" + s + "' is not an integer");
    }
    // virtual_time: a manual clock owned by the device, so exposures take no wall-clock time.
    std::unique_ptr<ManualClock> manual;
    if (options.virtual_time) manual = std::make_unique<ManualClock>();
    Clock* clock = manual.get();
    auto src = std::make_unique<SimCameraSource>(SimCameraOptics{}, std::move(scene), seed, clock);
    CameraCalibration cal;
    if (u->query.count("calibration")) {
      auto c = load_camera_calibration(u->query.at("calibration"));
      if (!c) return tl::unexpected(c.error());
      cal = *c;
    } else {
      cal = src->matching_calibration(25);
      cal.exposure_us = 20000;
    }
    CameraSpectrometerOptions o;
    o.identity = {"simulated camera", "sim-camera", "SIMCAM01", "simulator", 0, 0};
    struct Owning final : FrameSource {  // keeps the manual clock alive as long as the source
      std::unique_ptr<ManualClock> clock;
      std::unique_ptr<SimCameraSource> inner;
      [[nodiscard]] std::string describe() const override { return inner->describe(); }
      [[nodiscard]] std::string backend() const override { return inner->backend(); }
      Result<CameraImage> grab(std::chrono::milliseconds t) override { return inner->grab(t); }
      Result<AchievedControl> set_exposure(Microseconds e) override { return inner->set_exposure(e); }
      Result<AchievedControl> set_gain(double g) override { return inner->set_gain(g); }
      [[nodiscard]] int queued_frames() const override { return inner->queued_frames(); }
      Result<void> reopen() override { return inner->reopen(); }
    };
    auto owning = std::make_unique<Owning>();
    owning->clock = std::move(manual);
    owning->inner = std::move(src);
    auto s = CameraSpectrometer::open(std::move(owning), std::move(cal), o);
    if (!s) return tl::unexpected(s.error());
    return s;
  }

  auto cal = calibration_of(*u, text);
  if (!cal) return tl::unexpected(cal.error());
  VideoCaptureOptions vo;
  vo.width = cal->width;
  vo.height = cal->height;
  vo.fps = cal->fps;
  vo.pixel_format = cal->pixel_format;
  vo.exposure_us = cal->exposure_us;
  vo.gain = cal->gain;
  if (u->query.count("exposure_us")) {
    auto e = number_param(*u, "exposure_us", text);
    if (!e) return tl::unexpected(e.error());
    cal->exposure_us = vo.exposure_us = *e;
  }
  if (u->query.count("gain")) {
    auto g = number_param(*u, "gain", text);
    if (!g) return tl::unexpected(g.error());
    cal->gain = vo.gain = *g;
  }
  if (u->query.count("loop")) {
    const auto& l = u->query.at("loop");
    if (l != "0" && l != "1")
      return fail(Errc::invalid_argument,
                  "uri '" + std::string(text) + "': key 'loop': expected 0 or 1, got '" + l + "'");
    vo.loop = l == "1";
  }
  Result<std::unique_ptr<FrameSource>> src =
      u->kind == CameraUri::Kind::v4l2 ? open_v4l2_source(u->target, vo) : open_file_source(u->target, vo);
  if (!src) return tl::unexpected(src.error());
  auto s = CameraSpectrometer::open(std::move(*src), *cal);
  if (!s) return tl::unexpected(s.error());
  // A stored dark from the calibration: averaged over its frames now, so every acquire subtracts it.
  if (!cal->dark_frames.empty()) {
    VideoCaptureOptions dark_options = vo;
    dark_options.loop = true;
    auto dark_src = open_file_source(cal->dark_frames.string(), dark_options);
    if (!dark_src)
      return tl::unexpected(
          Error{dark_src.error().code, cal->source.string() + ": key 'dark.frames': " + dark_src.error().message});
    std::vector<CameraImage> frames;
    for (int k = 0; k < cal->dark_frame_count; ++k) {
      auto f = (*dark_src)->grab(std::chrono::milliseconds(2000));
      if (!f)
        return tl::unexpected(
            Error{f.error().code, cal->source.string() + ": key 'dark.frames': " + f.error().message});
      frames.push_back(std::move(*f));
    }
    auto dark = average_band(frames, *cal);
    if (!dark)
      return tl::unexpected(
          Error{dark.error().code, cal->source.string() + ": key 'dark.frames': " + dark.error().message});
    (*s)->set_dark(std::move(*dark), cal->dark_frame_count);
  }
  return s;
}

}  // namespace ramanbench::instruments
