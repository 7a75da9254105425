// One worker thread per spectrometer (docs/architecture.md, "Device workers"): it owns the Spectrometer opened from a URI,
// applies commands between acquisitions, acquires single / live / dark frames, subtracts the
// dark, runs the live processing and publishes each spectrum as an immutable snapshot.
// cancel_acquisition() (any thread, never waits) cuts a running acquisition short through
// its stop token, so a Stop never waits for a long integration.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string_view>
#include <thread>

#include "ramanbench/core/bench/status_board.hpp"
#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::core::bench {

// Opens a spectrometer by URI; `light` is what the coupled laser emits (simulators show the
// sample's Raman signal only while it emits).
using SpectrometerOpener = std::function<Result<std::unique_ptr<instruments::Spectrometer>>(
    std::string_view uri, instruments::LaserIlluminationFn light)>;

struct SpectrometerWorkerOptions {
  SpectrometerOpener open;                 // required
  instruments::LaserIlluminationFn light;  // the coupled laser (wavelength 0 when none)
  std::function<void()> notify;            // after each spectrum published
  // The power at the sample (mW) just before an exposure; empty without a recent reading.
  std::function<std::optional<double>()> power_at_sample;
  double integration_ms = 100;
  int accumulations = 1;
  ProcessingSettings processing;
  std::size_t queue_capacity = 64;
};

class SpectrometerWorker {
 public:
  SpectrometerWorker(StatusBoard& board, SpectrometerWorkerOptions options);
  ~SpectrometerWorker();  // cancels the acquisition, joins
  SpectrometerWorker(const SpectrometerWorker&) = delete;
  SpectrometerWorker& operator=(const SpectrometerWorker&) = delete;

  // Connect, Disconnect, Stop, SetIntegration, SetAccumulations, SetDarkSubtraction, TakeDark,
  // AcquireSingle, SetLive, Save, SetProcessing; others are ignored.
  PushResult submit(UiCommand command);
  void cancel_acquisition();

  [[nodiscard]] std::shared_ptr<const SpectrumSnapshot> latest() const { return spectra_.load(); }
  [[nodiscard]] std::uint64_t published() const { return spectra_.version(); }
  [[nodiscard]] std::vector<UiCommand> pending() const { return queue_.pending(); }

 private:
  struct State;
  void run(std::stop_token stop);

  StatusBoard& board_;
  SpectrometerWorkerOptions options_;
  UiCommandQueue queue_;
  LatestValue<SpectrumSnapshot> spectra_;
  std::mutex acquisition_mutex_;
  std::stop_source acquisition_stop_;
  std::jthread thread_;  // last: started after everything it uses exists
};

}  // namespace ramanbench::core::bench
