// The Batch panel's seam: load and validate a plan, run it with progress, cancel. DeviceBench
// talks only to this interface; batch_service.cpp adapts the plan runner (core/batch) to it.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>

#include "ramanbench/core/bench/status_board.hpp"

namespace ramanbench::core::bench {

class BatchService {
 public:
  virtual ~BatchService() = default;
  virtual void load(const std::string& plan_path) = 0;
  virtual void validate() = 0;
  virtual void run() = 0;     // never waits for the run; a running plan is left alone
  virtual void cancel() = 0;  // never waits
};

struct BatchContext {
  std::filesystem::path profile_dir;                     // laser profiles
  std::filesystem::path reference_standards_json;        // for [processing.xaxis] standard = NAME
  std::filesystem::path results_root = "batch-results";  // a plan's results go to ROOT/<plan stem>
  // The runner opens the plan's instruments itself (one owner per device handle): this lets
  // the bench's own workers go first, laser off. Returns an error line, or "" when released.
  std::function<std::string(std::stop_token)> release_instruments;
};

std::unique_ptr<BatchService> make_batch_service(StatusBoard& board, BatchContext context);

}  // namespace ramanbench::core::bench
