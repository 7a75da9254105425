// The Calibration panel's engine: SIL generation from a trajectory and a scenario's truth,
// then the cascaded EKF and its report (as `simulate-ai` + `calibrate`), on a background
// std::jthread. Progress is published by stage; cancellation is honoured between stages
// (the cascade itself runs to its end and its result is then discarded). The result is the
// parameter traces for the Fig 7-like plots and lambda_opt with sigma and plausibility.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ramanbench/core/bench/status_board.hpp"

namespace ramanbench::core::bench {

class CalibrationService {
 public:
  explicit CalibrationService(StatusBoard& board) : board_(board) {}
  ~CalibrationService();  // cancels and joins

  // Cancels and joins a previous run first (call it off the frame loop).
  void start(const std::string& trajectory_path, const std::string& scenario_path);
  void cancel();  // never waits

  static constexpr std::size_t k_max_trace_points = 400;  // per parameter, for display

 private:
  StatusBoard& board_;
  std::mutex mutex_;
  std::jthread run_;
};

}  // namespace ramanbench::core::bench
