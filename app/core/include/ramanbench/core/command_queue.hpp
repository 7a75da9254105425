// The bounded command queue in front of a device worker (docs/architecture.md, "Device workers"). Producers (the GUI
// frame loop, the CLI) only try-push and never wait for room. Three classes of command:
//  - settings coalesce: a pending command with the same key is replaced (latest wins), so
//    dragging a slider cannot fill the queue;
//  - safety commands (stop, emission off) are never dropped: they cancel the pending
//    commands they supersede and, when the queue is full, evict the oldest non-safety one;
//  - actions are queued in order and refused (dropped_full) when the queue is full.
// CommandTraits<T> tells the queue which class a command is in.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <stop_token>
#include <utility>
#include <vector>

namespace ramanbench::core {

enum class QueueClass { action, setting, safety };

// Specialise for each command type:
//   static QueueClass queue_class(const T&);
//   static std::size_t coalesce_key(const T&);              // settings with equal keys coalesce
//   static bool cancels(const T& safety, const T& pending);  // a safety command drops `pending`
template <class T>
struct CommandTraits;

enum class PushResult { queued, coalesced, dropped_full };

template <class T, class Traits = CommandTraits<T>>
class CommandQueue {
 public:
  explicit CommandQueue(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

  PushResult try_push(T command) { return try_push_or_return(std::move(command)).first; }

  // As try_push; a command refused because the queue is full comes back, so a caller whose
  // command carries a reply can answer it.
  std::pair<PushResult, std::optional<T>> try_push_or_return(T command) {
    PushResult result = PushResult::queued;
    {
      std::lock_guard lock(mutex_);
      const QueueClass cls = Traits::queue_class(command);
      if (cls == QueueClass::setting) {
        const std::size_t key = Traits::coalesce_key(command);
        auto same = std::find_if(items_.begin(), items_.end(), [&](const T& p) {
          return Traits::queue_class(p) == QueueClass::setting && Traits::coalesce_key(p) == key;
        });
        if (same != items_.end()) {
          *same = std::move(command);
          result = PushResult::coalesced;
        } else if (items_.size() >= capacity_) {
          return {PushResult::dropped_full, std::move(command)};
        } else {
          items_.push_back(std::move(command));
        }
      } else if (cls == QueueClass::safety) {
        std::erase_if(items_, [&](const T& p) {
          return Traits::queue_class(p) != QueueClass::safety && Traits::cancels(command, p);
        });
        if (items_.size() >= capacity_) {
          auto victim = std::find_if(items_.begin(), items_.end(),
                                     [](const T& p) { return Traits::queue_class(p) != QueueClass::safety; });
          if (victim != items_.end()) items_.erase(victim);
        }
        items_.push_back(std::move(command));  // may exceed capacity only with safety commands
      } else {
        if (items_.size() >= capacity_) return {PushResult::dropped_full, std::move(command)};
        items_.push_back(std::move(command));
      }
    }
    ready_.notify_one();
    return {result, std::nullopt};
  }

  std::optional<T> try_pop() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) return std::nullopt;
    T front = std::move(items_.front());
    items_.pop_front();
    return front;
  }

  // For the worker: waits until a command is pending, the timeout passes or stop is
  // requested. Returns whether a command is pending.
  template <class Rep, class Period>
  bool wait_for(std::stop_token stop, std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    return ready_.wait_for(lock, stop, timeout, [&] { return !items_.empty(); });
  }

  // The oldest safety command if one is pending, else the oldest command: a Stop never waits
  // behind settings queued before it.
  std::optional<T> try_pop_safety_first() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) return std::nullopt;
    auto it = std::find_if(items_.begin(), items_.end(),
                           [](const T& p) { return Traits::queue_class(p) == QueueClass::safety; });
    if (it == items_.end()) it = items_.begin();
    T item = std::move(*it);
    items_.erase(it);
    return item;
  }

  // Removes every pending command (a worker that stops answers them itself).
  std::deque<T> take_all() {
    std::lock_guard lock(mutex_);
    return std::exchange(items_, {});
  }

  [[nodiscard]] std::vector<T> pending() const {
    std::lock_guard lock(mutex_);
    return {items_.begin(), items_.end()};
  }

  [[nodiscard]] std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable_any ready_;
  std::deque<T> items_;
};

}  // namespace ramanbench::core
