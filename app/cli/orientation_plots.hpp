// PNG charts of `ramanbench orientation --plots DIR`, like the paper's Figs 9-10: tracking
// (reference angle about the AI axis with the uncalibrated and calibrated AI angles, and the
// AI rate) and drift (the two angle errors over time, against each reference available).
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "ramanbench/calibration/ins/orientation_eval.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::cli {

struct OrientationPlotInput {
  std::string title;  // e.g. "drive 0708, butterfly AI on body y"
  std::span<const double> rate_ref_rad_s, rate_ai_rad_s;
  const calibration::ins::OrientationComparison* truth = nullptr;     // against the integrated reference rate
  const calibration::ins::OrientationComparison* attitude = nullptr;  // against the reference attitude (optional)
};

Result<void> write_orientation_tracking_png(const std::filesystem::path& path, const OrientationPlotInput& in);
Result<void> write_orientation_drift_png(const std::filesystem::path& path, const OrientationPlotInput& in);

}  // namespace ramanbench::cli
