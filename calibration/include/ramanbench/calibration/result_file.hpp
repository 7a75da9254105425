// R.json, the calibration result file, as a typed contract: `write_result` writes a
// CalibrationReport (report_json gives the text), `read_result` reads back what the rest of
// the program uses — the acquisition plan ("excitation_nm = calibrated") and `orientation`.
// The key names live here and in report.cpp only (docs/calibration.md, "R.json").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/calibration/report.hpp"

namespace ramanbench::calibration {

// One entry of R.json's "parameters", each field as the file has it (absent: nullopt).
struct ResultParameter {
  std::string name;
  std::optional<double> value, sigma;
  bool has_prior = false;
  std::optional<double> prior_value, prior_sigma;
};

// What R.json states, for the commands that use a calibration. Every field is optional in
// the file; each user asks for what it needs and `missing_key` names the first absent
// component of a dotted key ("FILE: missing key 'parameters.k_eff_per_m'").
struct CalibrationResult {
  std::filesystem::path file;
  std::optional<std::string> geometry;  // "mach-zehnder" or "butterfly"
  bool converged = false;               // absent: false
  std::string status, reason;           // the cascade status and why it did not converge
  std::optional<Estimate> eps_k, bias_rad_s, lambda_opt_nm;
  bool lambda_plausible = true;  // absent: true (the plan checks the value itself)
  std::string lambda_plausible_reason;
  bool has_parameters = false;
  std::vector<ResultParameter> parameters;  // in the file's order

  [[nodiscard]] const ResultParameter* parameter(std::string_view name) const;
  // The value of parameters.NAME.value, or the error naming the first missing component.
  [[nodiscard]] Result<double> parameter_value(std::string_view name) const;
  // The value of parameters.NAME.prior.value, likewise.
  [[nodiscard]] Result<double> parameter_prior(std::string_view name) const;
  [[nodiscard]] Error missing_key(std::string_view dotted) const;
};

// Writes report_json(report) to `path` through the atomic writer.
Result<void> write_result(const std::filesystem::path& path, const CalibrationReport& report);

// Reads R.json. Errors name the file and the dotted key: not JSON, not an object, a key of
// the wrong type, an estimate (eps_k, bias_rad_s, lambda_opt_nm) without a finite value and
// sigma. A result that did not converge is returned, not refused: each user decides.
Result<CalibrationResult> read_result(const std::filesystem::path& path);

}  // namespace ramanbench::calibration
