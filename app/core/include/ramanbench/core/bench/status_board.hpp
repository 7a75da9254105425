// The one StatusSnapshot several bench threads contribute to (laser, spectrometer,
// calibration, batch, log): each updates its part of a draft under a short mutex, and a copy
// is published through a LatestValue, so the frame loop only ever swaps a pointer.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "ramanbench/core/latest_value.hpp"
#include "ramanbench/core/ui_model.hpp"

namespace ramanbench::core::bench {

class StatusBoard {
 public:
  explicit StatusBoard(std::function<void()> notify = {}) : notify_(std::move(notify)) { publish_locked_copy(); }

  // Applies `edit` to the draft and publishes the result; called from worker threads only.
  template <class Edit>
  void update(Edit&& edit) {
    std::shared_ptr<StatusSnapshot> copy;
    {
      std::lock_guard lock(mutex_);
      edit(draft_);
      summarise(draft_.device);
      copy = std::make_shared<StatusSnapshot>(draft_);
    }
    value_.publish(std::move(copy));
    if (notify_) notify_();
  }

  void log(LogLevel level, std::string text) {
    update([&](StatusSnapshot& s) { append_log(s, level, std::move(text)); });
  }

  // For edits that also log: appends to `s` (the draft inside update()).
  void append_log(StatusSnapshot& s, LogLevel level, std::string text) const {
    s.log.push_back({seconds_since_start(), level, std::move(text)});
    if (s.log.size() > k_log_lines) s.log.erase(s.log.begin());
  }

  [[nodiscard]] double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  [[nodiscard]] std::shared_ptr<const StatusSnapshot> latest() const { return value_.load(); }

  // The bench as a whole: connected while either instrument is, failed when one failed and
  // none is connected; the URI line names both.
  static void summarise(DeviceStatus& d) {
    const auto l = d.laser.connection, s = d.spectrometer.connection;
    if (l == Connection::connected || s == Connection::connected)
      d.connection = Connection::connected;
    else if (l == Connection::connecting || s == Connection::connecting)
      d.connection = Connection::connecting;
    else if (l == Connection::failed || s == Connection::failed)
      d.connection = Connection::failed;
    else
      d.connection = Connection::disconnected;
    d.uri = d.laser.uri;
    if (!d.spectrometer.uri.empty()) d.uri += (d.uri.empty() ? "" : ", ") + d.spectrometer.uri;
    if (!d.power_meter.uri.empty()) d.uri += (d.uri.empty() ? "" : ", ") + d.power_meter.uri;
  }

  static constexpr std::size_t k_log_lines = 200;

 private:
  void publish_locked_copy() { value_.publish(std::make_shared<StatusSnapshot>(draft_)); }

  std::function<void()> notify_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  StatusSnapshot draft_;
  LatestValue<StatusSnapshot> value_;
};

}  // namespace ramanbench::core::bench
