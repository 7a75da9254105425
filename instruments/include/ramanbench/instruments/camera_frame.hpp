// Camera frames and the FrameSource seam of the camera spectrometer: a plain 8/16-bit image
// (no OpenCV type crosses this header) and the interface every frame producer implements —
// V4L2 cameras and video/image-sequence files through cv::VideoCapture, and the simulator.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::instruments {

// Row-major samples, `channels` interleaved: 1 = luma, 2 = YUYV as V4L2 delivers it unconverted
// (Y in channel 0), 3 = BGR. 8-bit frames keep their values (max_value 255) in 16-bit storage.
struct CameraImage {
  int width = 0;
  int height = 0;
  int channels = 1;
  int bit_depth = 8;  // 8 or 16
  std::vector<std::uint16_t> samples;

  [[nodiscard]] std::uint16_t max_value() const {
    return static_cast<std::uint16_t>((1u << static_cast<unsigned>(bit_depth)) - 1u);
  }
  [[nodiscard]] std::uint16_t& at(int x, int y, int c = 0) {
    return samples[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(c)];
  }
  [[nodiscard]] std::uint16_t at(int x, int y, int c = 0) const {
    return samples[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(c)];
  }
  static CameraImage blank(int width, int height, int channels = 1, int bit_depth = 8);
};

// One channel: Y of YUYV, ITU-R BT.601 luma of BGR (as cv::cvtColor), the frame itself if mono.
Result<CameraImage> to_luma(const CameraImage& image);

// What the backend reported after a set: the value it actually uses, where it says.
struct AchievedControl {
  double requested = 0;
  std::optional<double> achieved;  // nullopt: the backend does not report the property
};

// A producer of frames. One owner; not thread-safe.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // "v4l2:/dev/video0", "images:frames/raman_%03d.png", "sim:camera".
  [[nodiscard]] virtual std::string describe() const = 0;
  [[nodiscard]] virtual std::string backend() const = 0;
  // The next frame; Errc::timeout when none arrives within `timeout`, Errc::device when the
  // source is exhausted or the frame cannot be decoded.
  virtual Result<CameraImage> grab(std::chrono::milliseconds timeout) = 0;
  // Exposure and gain: set, read back; Errc::unsupported when the source has no such control.
  virtual Result<AchievedControl> set_exposure(Microseconds exposure) = 0;
  virtual Result<AchievedControl> set_gain(double gain) = 0;
  // Frames already queued by the driver that predate a settings change (V4L2 buffers).
  [[nodiscard]] virtual int queued_frames() const = 0;
  // Mismatches between requested and achieved settings found when opening, one line each.
  [[nodiscard]] virtual std::vector<std::string> setting_notes() const { return {}; }
  virtual Result<void> reopen() = 0;
};

struct VideoCaptureOptions {
  int width = 0;  // 0 = leave the driver's default
  int height = 0;
  double fps = 0;
  std::string pixel_format = "YUYV";  // FOURCC requested from V4L2 cameras; "" = driver default
  std::optional<double> exposure_us;  // manual exposure; auto exposure/gain/white balance are off
  std::optional<double> gain;
  bool loop = true;  // files: start again after the last frame (a stand-in for a live camera)
};

// A V4L2 camera by index ("0") or path ("/dev/video0"), with CAP_V4L2.
Result<std::unique_ptr<FrameSource>> open_v4l2_source(const std::string& device, const VideoCaptureOptions& options);
// A video file or an image sequence given as a printf pattern ("frames/raman_%03d.png") or a
// single image file, through cv::VideoCapture (CAP_IMAGES for images, CAP_ANY for video).
Result<std::unique_ptr<FrameSource>> open_file_source(const std::string& pattern, const VideoCaptureOptions& options);

// PNG/TIFF/... through OpenCV's image codecs (8- or 16-bit, 1 or 3 channels); errors name the file.
Result<CameraImage> read_camera_image(const std::filesystem::path& path);
Result<void> write_camera_image(const std::filesystem::path& path, const CameraImage& image);
// 8-bit frames as a lossless FFV1 video (.avi/.mkv) through cv::VideoWriter, for tests and
// recordings; Errc::unsupported when this OpenCV build has no encoder for it.
Result<void> write_camera_video(const std::filesystem::path& path, std::span<const CameraImage> frames,
                                double fps = 10);

}  // namespace ramanbench::instruments
