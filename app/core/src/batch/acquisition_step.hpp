// One step of a batch plan at the instruments (docs/architecture.md, "The batch runner"): the
// step's spectrometer opened once and configured, darks taken with the laser off and kept per
// spectrometer, integration and accumulations, the laser set and settled (and regulated on the
// power meter), throw-away frames after a change, the exposure checked against a laser status
// read after it, and the spectrum with its metadata and summary row. A series step streams
// every frame to its file through the series recorder instead.
//
// Thread contract: the runner's thread only; it owns the spectrometers.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch_laser.hpp"
#include "ramanbench/core/batch/summary.hpp"
#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::core::batch {

struct TakenStep {
  SummaryRow row;
  std::string label;                          // "PS-1 785.00 nm repeat 2/3"
  std::optional<spectra::Spectrum> spectrum;  // empty for a series (its file is written)
  const std::vector<double>* dark = nullptr;  // the dark for this spectrum, when darks are taken
};

class AcquisitionStep {
 public:
  using Line = std::function<void(const std::string&)>;
  AcquisitionStep(const Plan& plan, const RunOptions& options, BatchLaser& laser,
                  std::function<Result<double>()> power_reader, Line progress, Line log)
      : plan_(plan),
        opt_(options),
        laser_(laser),
        power_reader_(std::move(power_reader)),
        progress_(std::move(progress)),
        log_(std::move(log)) {}

  Result<TakenStep> take(const Step& step);

 private:
  Result<instruments::Spectrometer*> spectrometer(const std::string& uri);
  Result<void> configure(instruments::Spectrometer& dev, double integration_ms, int accumulations);
  Result<instruments::SpectrumFrame> acquire(instruments::Spectrometer& dev, const std::string& uri);
  Result<const std::vector<double>*> dark_for(instruments::Spectrometer& dev, const std::string& uri,
                                              double integration_ms, int accumulations);
  Result<SummaryRow> take_series(const Step& step, instruments::Spectrometer& dev, const std::string& uri,
                                 double integration_ms, std::optional<double> at_sample);
  // The summary row of a step, built in this one place for single spectra and series.
  SummaryRow summary_row(const Step& step, double integration_ms, int accumulations, std::optional<double> at_sample,
                         std::string spectrometer) const;

  const Plan& plan_;
  const RunOptions& opt_;
  BatchLaser& laser_;
  std::function<Result<double>()> power_reader_;
  Line progress_, log_;
  std::map<std::string, std::unique_ptr<instruments::Spectrometer>> spectrometers_;
  std::map<std::string, std::vector<double>> darks_;  // by spectrometer + integration + accumulations
};

}  // namespace ramanbench::core::batch
