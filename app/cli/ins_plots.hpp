// PNG charts of the reference-trajectory run for `ramanbench ins --plots DIR`: the route
// (INS track over the RTK fixes, withheld fixes marked) and the errors (INS minus withheld
// fixes during outages, outage-end errors of the sweeps, estimated biases with 1-sigma).
#pragma once

#include <filesystem>
#include <span>
#include <vector>

#include "ramanbench/calibration/ins/ins_outage_eval.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::cli {

Result<void> write_ins_route_png(const std::filesystem::path& path, const calibration::ins::InsRun& run,
                                 std::span<const calibration::ins::GnssEpoch> gnss);

Result<void> write_ins_errors_png(const std::filesystem::path& path, const calibration::ins::InsRun& run,
                                  std::span<const calibration::ins::OutageSweep> sweeps);

}  // namespace ramanbench::cli
