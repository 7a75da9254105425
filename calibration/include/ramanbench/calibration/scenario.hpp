// A calibration scenario (TOML): the sensor ([sensor]), the true parameters the simulator
// uses ([truth], optional), the filter's priors ([nominal]: value and `_sigma` per
// parameter), the noise ([noise]) and filter settings ([filter]). Parsing checks every key:
// unknown keys and physically impossible values are errors naming the key and its line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/calibration/sensor_model.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration {

// What the world does ([noise]): the simulator draws from it. The filter never reads it; its
// own assumption is FilterConfig's (below).
struct NoiseConfig {
  double probability_sigma = 1e-3;   // detection noise on P
  double atom_number = 0;            // atoms detected per shot; 0 = no quantum projection noise
  double laser_phase_sigma_rad = 0;  // Gauss-Markov laser-phase jitter about [truth] laser_phase_rad (tau 10 s)
  std::uint64_t seed = 1;
};

// The read-out noise of one shot: detection noise plus quantum projection noise.
struct ReadoutNoise {
  double probability_sigma = 1e-3;  // detection noise on P
  double atom_number = 1e6;         // atoms detected per shot; 0 = no quantum projection noise
};

// How EKF1 and EKF2 account for each other (docs/calibration.md, "The cascade").
enum class Coupling {
  schmidt,   // the cross-covariance between the two filters' states is kept (Schmidt-Kalman)
  consider,  // 5.5 as written: only the R inflation; the cross-covariance is dropped
};

struct FilterConfig {
  // The filter's assumption about the read-out noise and the laser-phase jitter ([filter]
  // probability_sigma, atom_number, laser_phase_sigma_rad). Defaults: the sensor description
  // (docs/calibration.md, "Assumed and actual noise"), never [noise].
  ReadoutNoise assumed_noise{};
  double laser_phase_sigma_rad = 3e-3;
  // The actual noise scale is estimated from the innovations (adaptive R); the prior is the
  // assumption, worth this many shots.
  bool adaptive_noise = true;
  double noise_prior_shots = 5;
  // Innovations this many times (standard deviation) the assumed noise are not noise but a
  // model that does not fit (wrong priors, fringe slips): the run is reported diverged.
  double max_noise_scale = 5;
  // Errors of the reference rate the shots carry (docs/calibration.md, "The reference from the
  // INS"); 0 = a perfect reference. White: per shot, the gyro's angle random walk over one
  // sequence (ARW / sqrt(duration)); walk: its bias, which the AI bias state absorbs.
  double reference_rate_sigma_rad_s = 0;
  double reference_bias_walk_rad_s_per_sqrt_s = 0;
  Coupling coupling = Coupling::schmidt;
  double process_noise =
      1e-10;  // per AI cycle, in the state units u_i squared (docs/calibration.md, "Process and measurement noise")
  bool gauss_markov = false;  // true: the table's tau_i; false: random walks (tau -> infinity)
  double imu_step_s = 0.01;   // EKF1 propagation step between shots
  double gate_nis = 9.0;      // reject a shot when y^2/S exceeds this
  double ambiguity_phase_sigma_rad = 0.7853981633974483;  // predicted phase sigma beyond which a fringe is ambiguous
  double max_gated_fraction = 0.01;                       // more rejections than this: the model has failed
  double plausible_eps_max = 1e-4;                        // |k_hat/k_nom - 1| beyond this is implausible
  double plausible_band_nm = 1.0;                         // lambda_opt must lie within this of 780.241 nm
};

// Names of the model parameters as they appear in [truth], [nominal] and R.json.
inline constexpr std::array<std::string_view, 12> k_parameter_names{"k_eff_per_m",
                                                                    "two_photon_detuning_hz",
                                                                    "one_photon_detuning_hz",
                                                                    "rabi_frequency_hz",
                                                                    "laser_phase_rad",
                                                                    "contrast",
                                                                    "offset",
                                                                    "pulse_length_error",
                                                                    "residual_acceleration_mps2",
                                                                    "transverse_velocity_mps",
                                                                    "position_offset_m",
                                                                    "bias_rad_s"};

// The parameters as an array in k_parameter_names order, in the file's units (Hz, not rad/s).
std::array<double, 12> to_file_units(const ModelParams<double>& p);
ModelParams<double> from_file_units(const std::array<double, 12>& v);

struct Scenario {
  std::string name;
  SensorConfig sensor;
  std::optional<ModelParams<double>> truth;
  ModelParams<double> nominal{};
  ModelParams<double> nominal_sigma{};        // SI units, like nominal
  bool has_nominal_table = false;             // the file has a [nominal] table
  std::vector<std::string> nominal_defaults;  // parameters [nominal] does not give (built-in defaults used)
  NoiseConfig noise;
  FilterConfig filter;
};

// Built-in defaults of [nominal] for a sensor (docs/calibration.md, "Scenarios"), before the file applies.
Scenario default_scenario(Geometry g);

Result<Scenario> parse_scenario(std::string_view toml_text, std::string_view name);
Result<Scenario> read_scenario(const std::filesystem::path& path);

}  // namespace ramanbench::calibration
