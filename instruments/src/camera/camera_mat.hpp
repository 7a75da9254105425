// Private: CameraImage <-> cv::Mat for the camera sources (OpenCV core only; no capture headers).
#pragma once

#include <opencv2/core.hpp>

#include <string_view>

#include "ramanbench/instruments/camera_frame.hpp"

namespace ramanbench::instruments::detail {

// A CV_16UC(channels) view of the image's samples (no copy).
cv::Mat as_mat(const CameraImage& image);
// A copy of an 8/16-bit, 1-4 channel Mat; `what` names the source in errors.
Result<CameraImage> from_mat(const cv::Mat& mat, std::string_view what);

}  // namespace ramanbench::instruments::detail
