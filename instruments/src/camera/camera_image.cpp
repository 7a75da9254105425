// CameraImage helpers: blank frames, luma, and image files through OpenCV's codecs.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <system_error>

#include "camera/camera_mat.hpp"
#include "ramanbench/instruments/camera_frame.hpp"

namespace ramanbench::instruments {

CameraImage CameraImage::blank(int width, int height, int channels, int bit_depth) {
  CameraImage im;
  im.width = width;
  im.height = height;
  im.channels = channels;
  im.bit_depth = bit_depth;
  im.samples.assign(
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels), 0);
  return im;
}

Result<CameraImage> to_luma(const CameraImage& image) {
  if (image.channels == 1) return image;
  if (image.width <= 0 || image.height <= 0 ||
      image.samples.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                  static_cast<std::size_t>(image.channels))
    return fail(Errc::invalid_argument, "frame: sample count does not match its size");
  CameraImage out = CameraImage::blank(image.width, image.height, 1, image.bit_depth);
  if (image.channels == 2) {  // YUYV: Y is every other sample
    for (std::size_t i = 0; i < out.samples.size(); ++i) out.samples[i] = image.samples[2 * i];
    return out;
  }
  if (image.channels == 3) {
    const cv::Mat src = detail::as_mat(image);
    cv::Mat dst = detail::as_mat(out);
    cv::cvtColor(src, dst, cv::COLOR_BGR2GRAY);
    return out;
  }
  return fail(Errc::unsupported, "frame: " + std::to_string(image.channels) + " channels (expected 1, 2 or 3)");
}

namespace detail {

cv::Mat as_mat(const CameraImage& image) {
  // OpenCV only reads through this header; the const_cast lets one helper serve both ways.
  auto* data = const_cast<std::uint16_t*>(image.samples.data());
  return cv::Mat(image.height, image.width, CV_16UC(image.channels), data);
}

Result<CameraImage> from_mat(const cv::Mat& mat, std::string_view what) {
  if (mat.empty()) return fail(Errc::device, std::string(what) + ": empty frame");
  const int depth = mat.depth();
  if (depth != CV_8U && depth != CV_16U)
    return fail(Errc::unsupported, std::string(what) + ": pixel depth is neither 8 nor 16 bit");
  const int ch = mat.channels();
  if (ch == 4) {  // BGRA from some decoders: drop alpha
    cv::Mat bgr;
    cv::cvtColor(mat, bgr, cv::COLOR_BGRA2BGR);
    return from_mat(bgr, what);
  }
  if (ch < 1 || ch > 3) return fail(Errc::unsupported, std::string(what) + ": " + std::to_string(ch) + " channels");
  CameraImage out = CameraImage::blank(mat.cols, mat.rows, ch, depth == CV_8U ? 8 : 16);
  cv::Mat dst = as_mat(out);
  mat.convertTo(dst, CV_16U);
  return out;
}

}  // namespace detail

Result<CameraImage> read_camera_image(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail(Errc::not_found, path.string() + ": no such image file");
  cv::Mat m;
  try {
    m = cv::imread(path.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    return fail(Errc::parse_error, path.string() + ": cannot decode image (" + e.msg + ")");
  }
  if (m.empty()) return fail(Errc::parse_error, path.string() + ": cannot decode image (corrupt or unknown format)");
  return detail::from_mat(m, path.string());
}

Result<void> write_camera_image(const std::filesystem::path& path, const CameraImage& image) {
  if (image.bit_depth != 8 && image.bit_depth != 16)
    return fail(Errc::invalid_argument, path.string() + ": bit depth must be 8 or 16");
  if (image.channels != 1 && image.channels != 3)
    return fail(Errc::invalid_argument, path.string() + ": only 1- or 3-channel images are written");
  cv::Mat m;
  detail::as_mat(image).convertTo(m, image.bit_depth == 8 ? CV_8U : CV_16U);
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), m);
  } catch (const cv::Exception& e) {
    return fail(Errc::io_error, path.string() + ": cannot write image (" + e.msg + ")");
  }
  if (!ok) return fail(Errc::io_error, path.string() + ": cannot write image");
  return {};
}

}  // namespace ramanbench::instruments
