// AI shots as the simulator writes them and the calibration reads them (M.csv): per shot the
// time, the laser phase used, the measured transition probability and the trajectory
// quantities along the sensor axes. A comment line records the sensor, so a measurement file
// cannot be calibrated against a scenario of another geometry or timing.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/calibration/sensor_model.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration {

struct Shot {
  ShotInput input;
  double probability = 0;  // measured P
};

struct MeasurementSet {
  Geometry geometry = Geometry::butterfly;
  double T_s = 0;
  double cycle_s = 0;
  std::vector<Shot> shots;
};

std::string format_measurements_csv(const MeasurementSet& m);
Result<MeasurementSet> parse_measurements_csv(std::string_view text, std::string_view name);
Result<MeasurementSet> read_measurements_csv(const std::filesystem::path& path);

// The sensor of the file must be the scenario's; the error names what differs.
Result<void> check_measurements_match(const MeasurementSet& m, const SensorConfig& sensor, std::string_view name);

}  // namespace ramanbench::calibration
