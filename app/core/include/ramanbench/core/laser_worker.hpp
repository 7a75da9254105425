// One worker thread per laser for the CLI and the batch runner (docs/architecture.md, "Device
// workers"): a DeviceWorker whose handler is a LaserPoller. Commands come with a future for
// their result, answered after the poll that follows them; between commands the worker polls
// the status, beats the device watchdog under the safety policy's lease and publishes
// immutable snapshots. The GUI's laser is bench::LaserControl, the same loop on UiCommands.
//
// Thread contract: start() and stop() from the owning thread; submit(), renew_lease() and
// snapshot() from any thread, never waiting on the device. Only the worker thread touches the
// LaserSource once start() has returned.
#pragma once

#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "ramanbench/core/device_worker.hpp"
#include "ramanbench/core/laser_poller.hpp"

namespace ramanbench::core {

// A command's answer: the promise is kept once, and a command the queue drops unanswered
// (superseded by an emission off, or left when the worker stops) answers "cancelled".
class LaserReply {
 public:
  LaserReply() = default;
  explicit LaserReply(std::promise<Result<void>> p) : promise_(std::move(p)), open_(true) {}
  LaserReply(LaserReply&& o) noexcept : promise_(std::move(o.promise_)), open_(std::exchange(o.open_, false)) {}
  LaserReply& operator=(LaserReply&& o) noexcept {
    if (this != &o) {
      cancel("laser command superseded");
      promise_ = std::move(o.promise_);
      open_ = std::exchange(o.open_, false);
    }
    return *this;
  }
  ~LaserReply() { cancel("laser command superseded"); }

  void answer(Result<void> r) {
    if (!open_) return;
    open_ = false;
    promise_.set_value(std::move(r));
  }
  void cancel(const char* why) {
    if (open_) answer(fail(Errc::cancelled, why));
  }

 private:
  std::promise<Result<void>> promise_;
  bool open_ = false;
};

struct LaserCommand {
  LaserCommandKind kind;
  double value = 0;
  LaserReply reply;
};

// Emission off is the safety command: never dropped, and it supersedes a pending emission on.
template <>
struct CommandTraits<LaserCommand> {
  static QueueClass queue_class(const LaserCommand& c) {
    return c.kind == LaserCommandKind::disable_emission ? QueueClass::safety : QueueClass::action;
  }
  static std::size_t coalesce_key(const LaserCommand& c) { return static_cast<std::size_t>(c.kind); }
  static bool cancels(const LaserCommand&, const LaserCommand& pending) {
    return pending.kind == LaserCommandKind::enable_emission;
  }
};

class LaserWorker final : DeviceHandler<LaserCommand> {
 public:
  LaserWorker(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock,
              LaserWorkerOptions options = {});
  ~LaserWorker() override;  // stop()
  LaserWorker(const LaserWorker&) = delete;
  LaserWorker& operator=(const LaserWorker&) = delete;

  // Connects (emission off) on the calling thread, then starts the worker thread.
  Result<void> start();
  // Emission off (verified), disconnect, join. Idempotent.
  void stop();
  // stop(), and the laser's state as a status read after the off command shows it: an error
  // when the device did not answer (link lost, device hung or stopped), so a front end never
  // claims "emission off" it has not seen. Idempotent; later calls return the first answer.
  Result<instruments::LaserStatus> stop_verified();

  // Queues a command; the future gets its result. Errors at once when the queue is full.
  std::future<Result<void>> submit(LaserCommandKind kind, double value = 0.0);
  void renew_lease() { renew_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] std::shared_ptr<const LaserSnapshot> snapshot() const { return poller_.snapshot(); }

 private:
  void handle(LaserCommand& c) override;
  std::chrono::milliseconds step(std::stop_token stop) override;
  void finish() override;
  void take_lease_renewal();
  void answer_all();  // the commands run since the last poll, after it

  LaserPoller poller_;
  std::atomic<bool> renew_{false};
  std::atomic<bool> stopping_{false};
  std::vector<std::pair<LaserReply, Result<void>>> answered_;    // answered after the next poll
  std::optional<Result<instruments::LaserStatus>> final_state_;  // set by the first stop
  DeviceWorker<LaserCommand> worker_;                            // last: its thread stops before the rest goes
};

}  // namespace ramanbench::core
