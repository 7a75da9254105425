// The bench's laser side: a thread that owns the LaserWorker (which owns the LaserSource
// opened from a URI), turns the GUI's laser commands into worker commands under the arming
// rules, forwards the frame loop's lease renewals and publishes the mapped laser status.
// Safety commands (Stop, Disarm, emission off) are sent to the worker the moment they are
// taken from the queue, ahead of anything held back, and retried until the worker has them.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string_view>
#include <thread>

#include "ramanbench/core/bench/status_board.hpp"
#include "ramanbench/core/laser_worker.hpp"

namespace ramanbench::core::bench {

using LaserOpener = std::function<Result<std::unique_ptr<instruments::LaserSource>>(std::string_view uri)>;

// What the spectrometer's sample sees of the laser (read from the spectrometer thread).
struct LaserLight {
  bool emitting = false;
  double power_mw = 0, wavelength_nm = 0;
};

struct LaserControlOptions {
  LaserOpener open;           // required
  LaserWorkerOptions worker;  // poll period, lease, queue
  std::size_t queue_capacity = 64;
};

class LaserControl {
 public:
  LaserControl(StatusBoard& board, LaserControlOptions options);
  ~LaserControl();  // shutdown()
  LaserControl(const LaserControl&) = delete;
  LaserControl& operator=(const LaserControl&) = delete;

  // Connect, Disconnect, Arm, Disarm, Stop, SetEmission, SetPower, SetWavelength, ApplyLambdaOpt.
  PushResult submit(UiCommand command);
  // Emission off (verified), disconnect, join the thread. Idempotent; nothing is taken after.
  void shutdown();
  void renew_lease() { renew_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] LaserLight light() const;
  [[nodiscard]] std::vector<UiCommand> pending() const { return queue_.pending(); }

 private:
  struct State;
  void run(std::stop_token stop);

  StatusBoard& board_;
  LaserControlOptions options_;
  UiCommandQueue queue_;
  std::atomic<bool> renew_{false};
  LatestValue<LaserLight> light_;
  std::jthread thread_;
};

}  // namespace ramanbench::core::bench
