// A synchronous session over a LaserWorker, for a caller that runs one step after another on
// its own thread (the batch runner): each call renews the lease while it waits, and a stop
// request ends any wait. The GUI does not use it: its LaserControl never waits on the laser
// (docs/architecture.md, "Device workers").
//
// Thread contract: one caller thread per session; the worker it wraps stays owned elsewhere
// and must outlive the session.
#pragma once

#include <chrono>
#include <memory>
#include <stop_token>
#include <string_view>
#include <thread>

#include <fmt/core.h>

#include "ramanbench/core/laser_worker.hpp"

namespace ramanbench::core {

class LaserSession {
 public:
  LaserSession(LaserWorker& worker, std::stop_token stop) : worker_(worker), stop_(std::move(stop)) {}

  // Queues the command and waits for its result, renewing the lease meanwhile.
  Result<void> command(LaserCommandKind kind, double value = 0);
  [[nodiscard]] std::shared_ptr<const LaserSnapshot> snapshot() const { return worker_.snapshot(); }
  void renew() { worker_.renew_lease(); }

  // Waits (renewing the lease) until pred(snapshot) holds; a fresh poll is awaited first so a
  // snapshot from before the last command never satisfies it. Errors: cancelled on a stop
  // request, timeout naming `what` ("laser did not WHAT within N ms").
  template <class Pred>
  Result<void> wait_for(Pred pred, std::chrono::milliseconds timeout, std::string_view what) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + timeout;
    const auto first_poll = worker_.snapshot()->polls;
    for (;;) {
      worker_.renew_lease();
      const auto s = worker_.snapshot();
      if (s->polls > first_poll && pred(*s)) return {};
      if (stop_.stop_requested()) return fail(Errc::cancelled, "stopped by request");
      if (Clock::now() >= deadline)
        return fail(Errc::timeout, fmt::format("laser did not {} within {} ms", what, timeout.count()));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  // Sleeps for `d`, renewing the lease and watching for a stop request.
  Result<void> pause(std::chrono::milliseconds d);

 private:
  LaserWorker& worker_;
  std::stop_token stop_;
};

}  // namespace ramanbench::core
