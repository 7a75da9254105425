// DeviceBench: the operator GUI's BenchPort over the real instrument interfaces. A laser
// (LaserControl -> LaserPoller -> LaserSource from open_laser) and a spectrometer
// (SpectrometerWorker -> Spectrometer from open_spectrometer, coupled to that laser so a
// simulated sample shows Raman only while the laser emits), a power meter at the sample
// (PowerMeterWorker, its simulated sensor following the same laser), the calibration engine and the
// batch runner, each on its own thread. submit() only routes and try-pushes: safety commands
// go to the laser first and also cut a running acquisition short.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "ramanbench/core/bench/batch_service.hpp"
#include "ramanbench/core/bench/calibration_service.hpp"
#include "ramanbench/core/bench/laser_control.hpp"
#include "ramanbench/core/bench/power_meter_worker.hpp"
#include "ramanbench/core/bench/spectrometer_worker.hpp"
#include "ramanbench/core/bench/status_board.hpp"

namespace ramanbench::core::bench {

struct DeviceBenchOptions {
  std::string laser_uri, spectrometer_uri;         // connected at start when not empty
  std::string power_meter_uri;                     // connected at start when not empty
  std::filesystem::path profile_dir;               // laser profiles (assets/devices)
  std::filesystem::path reference_standards_json;  // batch plans' [processing.xaxis] standards
  std::filesystem::path batch_results_root = "batch-results";
  LaserOpener open_laser;                // default: instruments::open_laser
  SpectrometerOpener open_spectrometer;  // default: instruments::open_spectrometer, coupled to the laser
  PowerMeterOpener open_power_meter;     // default: instruments::open_power_meter, following the laser
  // A spectrum carries the meter's reading only if it is at most this old when the exposure starts.
  std::chrono::milliseconds power_reading_max_age{2000};
  LaserWorkerOptions laser_worker;
  double integration_ms = 100;
  int accumulations = 1;
  ProcessingSettings processing;
  std::vector<BandMarker> reference_bands;  // drawn on the plot (e.g. polystyrene)
  std::function<void()> notify;             // after each publish, from worker threads
};

class DeviceBench final : public BenchPort {
 public:
  explicit DeviceBench(DeviceBenchOptions options);
  ~DeviceBench() override;  // laser off first, then every thread joined

  PushResult submit(UiCommand command) override;
  [[nodiscard]] std::shared_ptr<const SpectrumSnapshot> latest_spectrum() const override;
  [[nodiscard]] std::shared_ptr<const StatusSnapshot> latest_status() const override;
  void renew_lease() override { laser_.renew_lease(); }

  [[nodiscard]] std::uint64_t spectra_published() const { return spectrometer_.published(); }
  [[nodiscard]] std::vector<UiCommand> pending_laser_commands() const { return laser_.pending(); }
  [[nodiscard]] std::vector<UiCommand> pending_spectrometer_commands() const { return spectrometer_.pending(); }

 private:
  void run_control(std::stop_token stop);
  [[nodiscard]] instruments::LaserIllumination illumination() const;  // what the laser emits now
  std::string release_instruments(std::stop_token stop);  // for the batch runner: all disconnected, laser off

  DeviceBenchOptions options_;
  StatusBoard board_;
  LaserControl laser_;
  PowerMeterWorker meter_;  // before the spectrometer, whose thread asks it for the power at the sample
  SpectrometerWorker spectrometer_;
  CalibrationService calibration_;
  std::unique_ptr<BatchService> batch_;
  UiCommandQueue control_;  // discovery, calibration, batch
  std::jthread control_thread_;
};

// The polystyrene bands of the reference-standards file, labelled "PS <shift>", for the plot.
std::vector<BandMarker> polystyrene_bands(const std::filesystem::path& reference_standards_json);

}  // namespace ramanbench::core::bench
