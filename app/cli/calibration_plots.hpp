// PNG plots of a calibration run: each parameter's estimate with its +-1 sigma band and the
// truth when known (like the paper's Fig 7), the sensitivity curves against T for both
// geometries with nominal and estimated k_eff (Fig 8), and the innovations with the gate.
#pragma once

#include <filesystem>
#include <vector>

#include "ramanbench/calibration/report.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::cli {

// Writes estimates.png, sensitivity.png and innovations.png into dir (created if needed).
Result<std::vector<std::filesystem::path>> write_calibration_plots(const std::filesystem::path& dir,
                                                                   const calibration::CascadeResult& result,
                                                                   const calibration::CalibrationReport& report,
                                                                   const calibration::Scenario& scenario);

}  // namespace ramanbench::cli
