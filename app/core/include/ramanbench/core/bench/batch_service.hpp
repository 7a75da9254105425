// The Batch panel's seam: load and validate a plan, run it with progress, cancel. DeviceBench
// talks only to this interface, so the plan runner can be wired in without touching it.
#pragma once

#include <memory>
#include <string>

#include "ramanbench/core/bench/status_board.hpp"

namespace ramanbench::core::bench {

class BatchService {
 public:
  virtual ~BatchService() = default;
  virtual void load(const std::string& plan_path) = 0;
  virtual void validate() = 0;
  virtual void run() = 0;
  virtual void cancel() = 0;
};

// The service this build provides (see batch_service.cpp).
std::unique_ptr<BatchService> make_batch_service(StatusBoard& board);

}  // namespace ramanbench::core::bench
