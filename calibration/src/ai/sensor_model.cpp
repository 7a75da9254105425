// Scale factors of the sensor model; the phase and read-out are templates in the header.
#include "ramanbench/calibration/sensor_model.hpp"

namespace ramanbench::calibration {

SensorModel::SensorModel(const SensorConfig& config)
    : config_(config), seq_(make_sequence(config.geometry)), paths_(make_path_structure(seq_)) {}

double SensorModel::rate_scale_factor(Geometry g, double k_eff_per_m, double T_s, double velocity_mps, double g_mps2) {
  if (g == Geometry::mach_zehnder) return 2.0 * k_eff_per_m * velocity_mps * T_s * T_s;
  return 0.5 * k_eff_per_m * g_mps2 * T_s * T_s * T_s;
}

double SensorModel::rate_scale_factor(double k_eff_per_m, double velocity_mps, double g_mps2) const {
  return rate_scale_factor(config_.geometry, k_eff_per_m, config_.T_s, velocity_mps, g_mps2);
}

}  // namespace ramanbench::calibration
