// summary.csv: one row per written spectrum (sample, excitation, repeat, file, integration,
// power, strongest peak, SNR, baseline convergence), rebuilt from the journal so that a
// resumed run never duplicates or loses a row.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::batch {

struct SummaryRow {
  std::size_t step = 0;
  std::string sample;
  double excitation_nm = 0;
  int repeat = 0;
  std::string file;                // stem relative to the out dir, e.g. "PS-1_ex785.00nm_r001"
  std::vector<std::string> files;  // every file written for it (relative)
  double integration_ms = 0;
  int accumulations = 1;
  double power_mw = 0;  // laser set-point
  std::optional<double> power_at_sample_mw;
  std::optional<double> peak_position;  // strongest peak, x unit of the processed spectrum
  std::optional<double> peak_height;
  std::optional<double> peak_snr;
  std::optional<bool> baseline_converged;  // none when processing is off
  std::string spectrometer;                // model and serial
  std::string timestamp_utc;
};

std::string summary_header();
std::string format_summary_row(const SummaryRow& row);
// The whole file, rows in step order.
std::string format_summary(const std::vector<SummaryRow>& rows);
// Reads summary.csv back (for reports); errors name file and line.
Result<std::vector<SummaryRow>> read_summary(const std::filesystem::path& path);

}  // namespace ramanbench::core::batch
