// One worker thread per laser (docs/architecture.md, "Device workers"): it owns the LaserSource, takes commands from a
// bounded queue, polls the status, beats the device watchdog under the safety policy's
// lease and publishes immutable snapshots; the GUI and CLI never wait on the device.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ramanbench/core/laser_safety.hpp"
#include "ramanbench/instruments/laser_source.hpp"

namespace ramanbench::core {

struct LaserSnapshot {
  instruments::LaserStatus status;
  instruments::LaserIdentity identity;
  bool connected = false;
  bool emission_requested = false;
  std::string last_error;       // latest driver or policy error, "" if none
  std::string shutdown_reason;  // why emission was last switched off by the policy
  std::uint64_t polls = 0;
  std::uint64_t beats = 0;
};

enum class LaserCommandKind : std::uint8_t { set_power_mw, set_wavelength_nm, arm, enable_emission, disable_emission };

struct LaserWorkerOptions {
  std::chrono::milliseconds poll_period{20};  // 50 Hz
  std::chrono::milliseconds lease{1000};      // the front end renews at least this often
  std::size_t queue_capacity = 16;
};

class LaserWorker {
 public:
  LaserWorker(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock,
              LaserWorkerOptions options = {});
  ~LaserWorker();  // stop()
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
  void renew_lease();
  [[nodiscard]] std::shared_ptr<const LaserSnapshot> snapshot() const;

 private:
  struct Command {
    LaserCommandKind kind;
    double value;
    std::promise<Result<void>> done;
  };
  void loop();
  Result<void> execute(const Command& c);
  void publish(const Result<instruments::LaserStatus>& status);

  std::unique_ptr<instruments::LaserSource> laser_;
  LaserWorkerOptions options_;
  LaserSafety safety_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Command> queue_;
  bool stopping_ = false;
  std::atomic<bool> lease_renew_{false};
  std::shared_ptr<const LaserSnapshot> snapshot_;
  std::string last_error_;
  std::uint64_t polls_ = 0;
  std::optional<Result<instruments::LaserStatus>> final_state_;  // set by the first stop
};

}  // namespace ramanbench::core
