// Frame -> spectrum: luma, optional flip, response linearisation, and the row band summed per
// column — a plain ROI reduce for a straight band, or a per-row sub-pixel remap (linear
// interpolation) that straightens a tilted/curved band and tilted/smiled lines first.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "camera/camera_mat.hpp"
#include "ramanbench/instruments/camera_spectrometer.hpp"

namespace ramanbench::instruments {
namespace {

// Linear response per sample value: max * (v / max)^gamma, or v itself.
std::vector<float> response_lut(int max_value, std::optional<double> gamma) {
  std::vector<float> lut(static_cast<std::size_t>(max_value) + 1);
  for (int v = 0; v <= max_value; ++v) {
    const double x = static_cast<double>(v);
    lut[static_cast<std::size_t>(v)] = static_cast<float>(gamma ? max_value * std::pow(x / max_value, *gamma) : x);
  }
  return lut;
}

}  // namespace

std::size_t BandSpectrum::saturated_columns() const {
  std::size_t n = 0;
  for (auto s : saturated) n += s ? 1 : 0;
  return n;
}

Result<BandSpectrum> extract_band(const CameraImage& frame, const CameraCalibration& c) {
  auto luma_r = to_luma(frame);
  if (!luma_r) return tl::unexpected(luma_r.error());
  const CameraImage& luma = *luma_r;
  if (auto ok = check_calibration_fits(c, luma.width, luma.height); !ok) return tl::unexpected(ok.error());
  cv::Mat raw = detail::as_mat(luma);  // CV_16UC1 view
  cv::Mat flipped;
  if (c.flip_horizontal) {
    cv::flip(raw, flipped, 1);
    raw = flipped;
  }
  const int max_value = luma.max_value();
  const int w = luma.width;
  BandSpectrum out;
  out.sum.assign(static_cast<std::size_t>(w), 0.0);
  out.saturated.assign(static_cast<std::size_t>(w), 0);

  cv::Mat saturated_mask;  // 255 where a sample sits at the sensor maximum
  cv::compare(raw, cv::Scalar(max_value), saturated_mask, cv::CMP_GE);

  if (c.band.straight()) {
    const cv::Rect roi(0, c.band.first_row, w, c.band.rows);
    cv::Mat sums;
    if (!c.response_gamma) {
      cv::reduce(raw(roi), sums, 0, cv::REDUCE_SUM, CV_32S);  // exact integer sums
      for (int x = 0; x < w; ++x) out.sum[static_cast<std::size_t>(x)] = sums.at<std::int32_t>(0, x);
    } else {
      const auto lut = response_lut(max_value, c.response_gamma);
      cv::Mat lin(c.band.rows, w, CV_32F);
      for (int r = 0; r < c.band.rows; ++r) {
        const auto* src = raw.ptr<std::uint16_t>(c.band.first_row + r);
        auto* dst = lin.ptr<float>(r);
        for (int x = 0; x < w; ++x) dst[x] = lut[src[x]];
      }
      cv::reduce(lin, sums, 0, cv::REDUCE_SUM, CV_64F);
      for (int x = 0; x < w; ++x) out.sum[static_cast<std::size_t>(x)] = sums.at<double>(0, x);
    }
    cv::Mat sat;
    cv::reduce(saturated_mask(roi), sat, 0, cv::REDUCE_MAX);
    for (int x = 0; x < w; ++x) out.saturated[static_cast<std::size_t>(x)] = sat.at<std::uint8_t>(0, x) ? 1 : 0;
    return out;
  }

  // Row d of the straightened band at column x samples the frame at
  // (x + tilt*d + smile*d^2, centre(x) + d): lines become vertical, the band horizontal.
  cv::Mat lin(raw.rows, raw.cols, CV_32F);
  const auto lut = response_lut(max_value, c.response_gamma);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* src = raw.ptr<std::uint16_t>(y);
    auto* dst = lin.ptr<float>(y);
    for (int x = 0; x < w; ++x) dst[x] = lut[src[x]];
  }
  cv::Mat map_x(c.band.rows, w, CV_32F), map_y(c.band.rows, w, CV_32F);
  const double half = (c.band.rows - 1) / 2.0;
  std::vector<double> centre(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) centre[static_cast<std::size_t>(x)] = c.band.centre_row(x);
  for (int k = 0; k < c.band.rows; ++k) {
    const double d = k - half;
    const double dx = c.band.line_tilt * d + c.band.line_smile * d * d;
    auto* mx = map_x.ptr<float>(k);
    auto* my = map_y.ptr<float>(k);
    for (int x = 0; x < w; ++x) {
      mx[x] = static_cast<float>(x + dx);
      my[x] = static_cast<float>(centre[static_cast<std::size_t>(x)] + d);
    }
  }
  cv::Mat band;
  cv::remap(lin, band, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat sums;
  cv::reduce(band, sums, 0, cv::REDUCE_SUM, CV_64F);
  for (int x = 0; x < w; ++x) out.sum[static_cast<std::size_t>(x)] = sums.at<double>(0, x);
  cv::Mat sat_band, sat;
  cv::remap(saturated_mask, sat_band, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::reduce(sat_band, sat, 0, cv::REDUCE_MAX);
  for (int x = 0; x < w; ++x) out.saturated[static_cast<std::size_t>(x)] = sat.at<std::uint8_t>(0, x) ? 1 : 0;
  return out;
}

Result<std::vector<double>> average_band(std::span<const CameraImage> frames, const CameraCalibration& c) {
  if (frames.empty()) return fail(Errc::invalid_argument, "dark: no frames to average");
  std::vector<double> acc;
  for (const auto& f : frames) {
    auto b = extract_band(f, c);
    if (!b) return tl::unexpected(b.error());
    if (acc.empty()) acc.assign(b->sum.size(), 0.0);
    if (b->sum.size() != acc.size()) return fail(Errc::invalid_argument, "dark: frames of different widths");
    for (std::size_t i = 0; i < acc.size(); ++i) acc[i] += b->sum[i];
  }
  for (auto& v : acc) v /= static_cast<double>(frames.size());
  return acc;
}

}  // namespace ramanbench::instruments
