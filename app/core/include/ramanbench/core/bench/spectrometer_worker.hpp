// One worker thread per spectrometer (docs/architecture.md, "Device workers"): it owns the Spectrometer opened from a URI,
// applies commands between acquisitions, acquires single / live / dark frames, subtracts the
// dark, runs the live processing and publishes each spectrum as an immutable snapshot.
// cancel_acquisition() (any thread, never waits) cuts a running acquisition short through
// its stop token, so a Stop never waits for a long integration.
//
// Thread contract: submit(), cancel_acquisition(), latest(), published() and pending() from
// any thread, never waiting on the device; the device and its state live on the worker thread.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string_view>
#include <thread>

#include "ramanbench/core/bench/status_board.hpp"
#include "ramanbench/core/device_worker.hpp"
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

class SpectrometerWorker final : DeviceHandler<UiCommand> {
 public:
  SpectrometerWorker(StatusBoard& board, SpectrometerWorkerOptions options);
  ~SpectrometerWorker() override;  // cancels the acquisition, joins
  SpectrometerWorker(const SpectrometerWorker&) = delete;
  SpectrometerWorker& operator=(const SpectrometerWorker&) = delete;

  // Connect, Disconnect, Stop, SetIntegration, SetAccumulations, SetDarkSubtraction, TakeDark,
  // AcquireSingle, SetLive, Save, SetProcessing; others are ignored.
  PushResult submit(UiCommand command) { return worker_.submit(std::move(command)); }
  void cancel_acquisition();

  [[nodiscard]] std::shared_ptr<const SpectrumSnapshot> latest() const { return spectra_.load(); }
  [[nodiscard]] std::uint64_t published() const { return spectra_.version(); }
  [[nodiscard]] std::vector<UiCommand> pending() const { return worker_.pending(); }

 private:
  using SteadyTime = std::chrono::steady_clock::time_point;

  void handle(UiCommand& c) override;
  std::chrono::milliseconds step(std::stop_token stop) override;

  void on(const cmd::Connect& c);
  void on(const cmd::Disconnect&) { disconnect(); }
  void on(const cmd::Stop&);
  void on(const cmd::SetIntegration& c);
  void on(const cmd::SetAccumulations& c);
  void on(const cmd::SetDarkSubtraction& c);
  void on(const cmd::TakeDark&);
  void on(const cmd::AcquireSingle&);
  void on(const cmd::SetLive& c);
  void on(const cmd::Save& c) { save(c.path); }
  void on(const cmd::SetProcessing& c) { processing_ = c.settings; }
  template <class Other>
  void on(const Other&) {}  // not a spectrometer command

  void warn(const std::string& text);
  void publish_status();
  void apply_settings();
  void disconnect();
  void save(const std::string& path);
  void keep_frame(const instruments::SpectrumFrame& frame, std::optional<double> power_at_sample_mw);

  StatusBoard& board_;
  SpectrometerWorkerOptions options_;
  LatestValue<SpectrumSnapshot> spectra_;
  std::mutex acquisition_mutex_;
  std::stop_source acquisition_stop_;
  // Worker-thread state.
  std::unique_ptr<instruments::Spectrometer> device_;
  std::string uri_;
  SpectrometerStatus status_;
  ProcessingSettings processing_;
  std::vector<double> dark_;
  std::shared_ptr<const SpectrumSnapshot> last_;
  std::optional<spectra::Spectrum> last_saved_form_;  // x in nm, metadata from the device
  bool single_pending_ = false;
  bool dark_pending_ = false;
  bool status_dirty_ = true;
  std::uint64_t sequence_ = 0;
  double rate_hz_ = 0;
  SteadyTime last_acquired_{}, last_status_{}, last_temperature_{}, retry_after_{};
  DeviceWorker<UiCommand> worker_;  // last: started after everything it uses exists
};

}  // namespace ramanbench::core::bench
