// The one way a device runs (docs/architecture.md, "Device workers"): a thread that owns the
// device handle, takes commands from a bounded CommandQueue, does the device's periodic work
// between commands and stops on its stop_token. The laser, spectrometer and power-meter workers
// are handlers of this loop; each publishes what it sees through a LatestValue.
//
// Thread contract: submit() and pending() may be called from any thread and never wait on the
// device. The handler's members run on the worker thread only, from start() until stop()
// returns; finish() runs there last, so the handler leaves the device safe before the thread
// ends.
#pragma once

#include <chrono>
#include <cstddef>
#include <stop_token>
#include <thread>
#include <utility>
#include <vector>

#include "ramanbench/core/command_queue.hpp"

namespace ramanbench::core {

template <class Command>
class DeviceHandler {
 public:
  virtual ~DeviceHandler() = default;
  // One command, taken from the queue.
  virtual void handle(Command& command) = 0;
  // The device's periodic work (a poll, an acquisition, a reading). Returns how long the loop
  // may wait for a command before the next step; zero to step again at once.
  virtual std::chrono::milliseconds step(std::stop_token stop) = 0;
  // After the last step, on the worker thread: emission off, disconnect.
  virtual void finish() {}
};

// fifo: commands in the order they came. safety_first: a pending safety command goes ahead of
// older ones (the laser: a Stop never waits behind settings; a worker whose Stop must follow
// an earlier "live on" keeps fifo).
enum class TakeOrder { fifo, safety_first };

template <class Command, class Traits = CommandTraits<Command>>
class DeviceWorker {
 public:
  DeviceWorker(std::size_t queue_capacity, TakeOrder order) : queue_(queue_capacity), order_(order) {}
  ~DeviceWorker() { stop(); }
  DeviceWorker(const DeviceWorker&) = delete;
  DeviceWorker& operator=(const DeviceWorker&) = delete;

  // The handler must outlive the thread: an owner starts the worker at the end of its
  // constructor and stops it at the start of its destructor.
  void start(DeviceHandler<Command>& handler) {
    thread_ = std::jthread([this, &handler](std::stop_token st) { run(handler, std::move(st)); });
  }
  // Requests a stop and joins; the handler's finish() has run when this returns. Idempotent.
  void stop() {
    thread_.request_stop();
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] bool running() const { return thread_.joinable(); }

  PushResult submit(Command command) { return queue_.try_push(std::move(command)); }
  [[nodiscard]] std::vector<Command> pending() const { return queue_.pending(); }
  [[nodiscard]] std::stop_token stop_token() const { return thread_.get_stop_token(); }

  // For a handler that drains the queue itself (after its thread has stopped, for example).
  CommandQueue<Command, Traits>& queue() { return queue_; }

 private:
  void run(DeviceHandler<Command>& handler, std::stop_token stop) {
    while (!stop.stop_requested()) {
      while (!stop.stop_requested()) {
        auto c = order_ == TakeOrder::safety_first ? queue_.try_pop_safety_first() : queue_.try_pop();
        if (!c) break;
        handler.handle(*c);
      }
      if (stop.stop_requested()) break;
      const auto wait = handler.step(stop);
      if (wait.count() > 0) queue_.wait_for(stop, wait);
    }
    handler.finish();
  }

  CommandQueue<Command, Traits> queue_;
  TakeOrder order_;
  std::jthread thread_;  // last: stopped before the queue goes
};

}  // namespace ramanbench::core
