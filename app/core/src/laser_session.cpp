// The batch runner's synchronous laser session (laser_session.hpp).
#include "ramanbench/core/laser_session.hpp"

#include <algorithm>

namespace ramanbench::core {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

Result<void> LaserSession::command(LaserCommandKind kind, double value) {
  worker_.renew_lease();
  auto f = worker_.submit(kind, value);
  while (f.wait_for(20ms) != std::future_status::ready) worker_.renew_lease();
  return f.get();
}

Result<void> LaserSession::pause(std::chrono::milliseconds d) {
  const auto deadline = Clock::now() + d;
  while (Clock::now() < deadline) {
    worker_.renew_lease();
    if (stop_.stop_requested()) return fail(Errc::cancelled, "stopped by request");
    std::this_thread::sleep_for(std::min<Clock::duration>(deadline - Clock::now(), 20ms));
  }
  return {};
}

}  // namespace ramanbench::core
