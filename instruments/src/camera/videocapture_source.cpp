// The FrameSource over cv::VideoCapture: V4L2 cameras (CAP_V4L2, by index or /dev/videoN, fixed
// pixel format, auto exposure / gain / white balance off, every set read back) and video files
// or image sequences (CAP_IMAGES / CAP_ANY) as deterministic stand-ins. The only source file
// that includes OpenCV's videoio header.
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fmt/core.h>
#include <system_error>

#include "camera/camera_mat.hpp"
#include "ramanbench/instruments/camera_frame.hpp"

namespace ramanbench::instruments {
namespace {

bool is_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// Numbered file of a printf pattern ("raman_%03d.png", 7 -> "raman_007.png").
std::string pattern_file(const std::string& pattern, int index) {
  std::string out;
  const auto pos = pattern.find('%');
  if (pos == std::string::npos) return pattern;
  const auto d = pattern.find('d', pos);
  if (d == std::string::npos) return pattern;
  const std::string spec = pattern.substr(pos + 1, d - pos - 1);
  int width = 0;
  std::from_chars(spec.data(), spec.data() + spec.size(), width);
  std::string num = std::to_string(index);
  if (static_cast<int>(num.size()) < width) num.insert(0, static_cast<std::size_t>(width) - num.size(), '0');
  return pattern.substr(0, pos) + num + pattern.substr(d + 1);
}

class VideoCaptureSource final : public FrameSource {
 public:
  enum class Kind { v4l2, images, video };
  VideoCaptureSource(Kind kind, std::string target, VideoCaptureOptions options)
      : kind_(kind), target_(std::move(target)), options_(std::move(options)) {}

  Result<void> open() {
    cap_.release();
    position_ = 0;
    try {
      if (kind_ == Kind::v4l2) {
        const bool by_index = is_digits(target_);
        const bool ok = by_index ? cap_.open(std::stoi(target_), cv::CAP_V4L2) : cap_.open(target_, cv::CAP_V4L2);
        if (!ok || !cap_.isOpened())
          return fail(Errc::not_found,
                      "camera '" + target_ + "': cannot open the V4L2 device (missing, busy or no permission)");
        configure_v4l2();
      } else {
        const int api = kind_ == Kind::images ? cv::CAP_IMAGES : cv::CAP_ANY;
        if (!cap_.open(target_, api) || !cap_.isOpened())
          return fail(Errc::not_found,
                      "camera-file '" + target_ + "': cannot open (no such file, or no decoder for it)");
        const double count = cap_.get(cv::CAP_PROP_FRAME_COUNT);
        frame_count_ = count > 0 && std::isfinite(count) ? static_cast<long>(count) : -1;
      }
    } catch (const cv::Exception& e) {
      return fail(Errc::device, "camera '" + target_ + "': " + e.msg);
    }
    return {};
  }

  [[nodiscard]] std::string describe() const override {
    switch (kind_) {
      case Kind::v4l2: return "v4l2:" + target_;
      case Kind::images: return "images:" + target_;
      case Kind::video: return "video:" + target_;
    }
    return target_;
  }
  [[nodiscard]] std::string backend() const override {
    try {
      return cap_.isOpened() ? cap_.getBackendName() : "closed";
    } catch (const cv::Exception&) {
      return "unknown";
    }
  }

  Result<CameraImage> grab(std::chrono::milliseconds /*timeout*/) override {
    // V4L2 reads wait in select() with OpenCV's own bounded timeout (10 s by default); file
    // reads never block. Either way a read that gives nothing is an error, never a hang.
    // (OPENCV_VIDEOIO_V4L_SELECT_TIMEOUT, in seconds, sets OpenCV's bound for a whole process.)
    if (!cap_.isOpened()) return fail(Errc::device, describe() + ": not open");
    cv::Mat m;
    bool ok = false;
    try {
      ok = cap_.read(m);
    } catch (const cv::Exception& e) {
      return fail(Errc::device, describe() + ": frame " + std::to_string(position_) + ": " + e.msg);
    }
    if (!ok || m.empty()) {
      if (kind_ == Kind::v4l2)
        return fail(Errc::timeout, describe() + ": no frame from the camera (streaming stopped or timed out)");
      if (frame_count_ >= 0 && position_ < frame_count_)
        return fail(Errc::parse_error, describe() + ": frame " + std::to_string(position_) + " (" +
                                           pattern_file(target_, static_cast<int>(first_index_ + position_)) +
                                           ") cannot be decoded");
      if (position_ == 0) return fail(Errc::device, describe() + ": delivers no frames");
      if (!options_.loop) return fail(Errc::device, describe() + ": no more frames after " + std::to_string(position_));
      if (auto r = open(); !r) return tl::unexpected(r.error());
      try {
        ok = cap_.read(m);
      } catch (const cv::Exception& e) {
        return fail(Errc::device, describe() + ": " + e.msg);
      }
      if (!ok || m.empty()) return fail(Errc::device, describe() + ": delivers no frames after starting again");
    }
    ++position_;
    return detail::from_mat(m, describe());
  }

  Result<AchievedControl> set_exposure(Microseconds exposure) override {
    AchievedControl a{static_cast<double>(exposure.count()), std::nullopt};
    if (kind_ != Kind::v4l2) return fail(Errc::unsupported, describe() + ": files have a fixed exposure");
    // V4L2_CID_EXPOSURE_ABSOLUTE is in units of 100 us.
    (void)cap_.set(cv::CAP_PROP_EXPOSURE, a.requested / 100.0);
    const double got = cap_.get(cv::CAP_PROP_EXPOSURE);
    if (got > 0) a.achieved = got * 100.0;
    return a;
  }

  Result<AchievedControl> set_gain(double gain) override {
    AchievedControl a{gain, std::nullopt};
    if (kind_ != Kind::v4l2) return fail(Errc::unsupported, describe() + ": files have a fixed gain");
    (void)cap_.set(cv::CAP_PROP_GAIN, gain);
    const double got = cap_.get(cv::CAP_PROP_GAIN);
    if (got >= 0) a.achieved = got;
    return a;
  }

  [[nodiscard]] int queued_frames() const override {
    if (kind_ != Kind::v4l2) return 0;
    const double b = cap_.get(cv::CAP_PROP_BUFFERSIZE);
    return b > 0 && b < 64 ? static_cast<int>(b) : 4;
  }
  [[nodiscard]] std::vector<std::string> setting_notes() const override { return notes_; }
  Result<void> reopen() override { return open(); }

  void set_first_index(long i) { first_index_ = i; }

 private:
  // Set, then get: drivers ignore or round what they cannot do, and the backends differ.
  void check(int prop, double value, const char* name) {
    const bool accepted = cap_.set(prop, value);
    const double got = cap_.get(prop);
    if (!accepted || std::fabs(got - value) > 1e-6 * std::max(1.0, std::fabs(value)))
      notes_.push_back(
          fmt::format("{} requested {}, camera reports {}{}", name, value, got, accepted ? "" : " (set refused)"));
  }
  void configure_v4l2() {
    if (options_.pixel_format.size() == 4) {
      const auto& f = options_.pixel_format;
      check(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]), "pixel format");
    }
    if (options_.width > 0) check(cv::CAP_PROP_FRAME_WIDTH, options_.width, "width");
    if (options_.height > 0) check(cv::CAP_PROP_FRAME_HEIGHT, options_.height, "height");
    if (options_.fps > 0) check(cv::CAP_PROP_FPS, options_.fps, "fps");
    check(cv::CAP_PROP_AUTO_EXPOSURE, 1, "auto exposure (1 = manual)");
    check(cv::CAP_PROP_AUTO_WB, 0, "auto white balance");
    if (options_.exposure_us) check(cv::CAP_PROP_EXPOSURE, *options_.exposure_us / 100.0, "exposure (100 us units)");
    if (options_.gain) check(cv::CAP_PROP_GAIN, *options_.gain, "gain");
  }

  Kind kind_;
  std::string target_;
  VideoCaptureOptions options_;
  cv::VideoCapture cap_;
  long position_ = 0;
  long frame_count_ = -1;
  long first_index_ = 0;
  std::vector<std::string> notes_;
};

// A single still image, decoded afresh on every grab (a camera pointed at a fixed scene).
class StillImageSource final : public FrameSource {
 public:
  explicit StillImageSource(std::filesystem::path path) : path_(std::move(path)) {}
  [[nodiscard]] std::string describe() const override { return "image:" + path_.string(); }
  [[nodiscard]] std::string backend() const override { return "imgcodecs"; }
  Result<CameraImage> grab(std::chrono::milliseconds) override { return read_camera_image(path_); }
  Result<AchievedControl> set_exposure(Microseconds) override {
    return fail(Errc::unsupported, describe() + ": files have a fixed exposure");
  }
  Result<AchievedControl> set_gain(double) override { return fail(Errc::unsupported, describe() + ": fixed gain"); }
  [[nodiscard]] int queued_frames() const override { return 0; }
  Result<void> reopen() override { return {}; }

 private:
  std::filesystem::path path_;
};

bool image_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".png" || e == ".tif" || e == ".tiff" || e == ".pgm" || e == ".ppm" || e == ".bmp" || e == ".jpg" ||
         e == ".jpeg";
}

}  // namespace

Result<void> write_camera_video(const std::filesystem::path& path, std::span<const CameraImage> frames, double fps) {
  if (frames.empty()) return fail(Errc::invalid_argument, path.string() + ": no frames to write");
  const auto& first = frames.front();
  cv::VideoWriter w;
  try {
    if (!w.open(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps,
                cv::Size(first.width, first.height), true))
      return fail(Errc::unsupported, path.string() + ": no FFV1 video encoder in this OpenCV build");
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const auto& f = frames[k];
      if (f.width != first.width || f.height != first.height || f.bit_depth != 8)
        return fail(Errc::invalid_argument, path.string() + ": frame " + std::to_string(k) + " is not 8-bit " +
                                                std::to_string(first.width) + "x" + std::to_string(first.height));
      auto luma = to_luma(f);
      if (!luma) return tl::unexpected(luma.error());
      cv::Mat grey, bgr;
      detail::as_mat(*luma).convertTo(grey, CV_8U);
      cv::merge(std::vector<cv::Mat>{grey, grey, grey}, bgr);
      w.write(bgr);
    }
    w.release();
  } catch (const cv::Exception& e) {
    return fail(Errc::io_error, path.string() + ": " + e.msg);
  }
  return {};
}

Result<std::unique_ptr<FrameSource>> open_v4l2_source(const std::string& device, const VideoCaptureOptions& options) {
  auto src = std::make_unique<VideoCaptureSource>(VideoCaptureSource::Kind::v4l2, device, options);
  if (auto r = src->open(); !r) return tl::unexpected(r.error());
  return std::unique_ptr<FrameSource>(std::move(src));
}

Result<std::unique_ptr<FrameSource>> open_file_source(const std::string& pattern, const VideoCaptureOptions& options) {
  std::error_code ec;
  const std::filesystem::path p(pattern);
  const bool has_pattern = pattern.find('%') != std::string::npos;
  if (!has_pattern) {
    if (!std::filesystem::is_regular_file(p, ec))
      return fail(Errc::not_found, "camera-file '" + pattern + "': no such file");
    if (image_extension(p)) {
      auto first = read_camera_image(p);  // a corrupt still is an error now, not at the first acquire
      if (!first) return tl::unexpected(first.error());
      return std::unique_ptr<FrameSource>(std::make_unique<StillImageSource>(p));
    }
    auto src = std::make_unique<VideoCaptureSource>(VideoCaptureSource::Kind::video, pattern, options);
    if (auto r = src->open(); !r) return tl::unexpected(r.error());
    return std::unique_ptr<FrameSource>(std::move(src));
  }
  // CAP_IMAGES starts at the first of indices 0..4 that exists; say which files were looked for.
  long first = -1;
  for (int i = 0; i < 5 && first < 0; ++i)
    if (std::filesystem::is_regular_file(pattern_file(pattern, i), ec)) first = i;
  if (first < 0)
    return fail(Errc::not_found, "camera-file '" + pattern + "': no file matches the pattern (looked for " +
                                     pattern_file(pattern, 0) + " ... " + pattern_file(pattern, 4) + ")");
  auto src = std::make_unique<VideoCaptureSource>(VideoCaptureSource::Kind::images, pattern, options);
  src->set_first_index(first);
  if (auto r = src->open(); !r) return tl::unexpected(r.error());
  return std::unique_ptr<FrameSource>(std::move(src));
}

}  // namespace ramanbench::instruments
