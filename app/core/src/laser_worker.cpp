// The laser worker thread: commands, status polling, heartbeat, snapshots, safe shutdown.
#include "ramanbench/core/laser_worker.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <vector>

namespace ramanbench::core {

LaserWorker::LaserWorker(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock,
                         LaserWorkerOptions options)
    : laser_(std::move(laser)),
      options_(options),
      safety_(clock, options.lease),
      snapshot_(std::make_shared<LaserSnapshot>()) {}

LaserWorker::~LaserWorker() { stop(); }

Result<void> LaserWorker::start() {
  if (auto c = laser_->connect(); !c) return c;
  publish(laser_->status());
  safety_.renew_lease();
  thread_ = std::thread([this] { loop(); });
  return {};
}

void LaserWorker::stop() { (void)stop_verified(); }

Result<instruments::LaserStatus> LaserWorker::stop_verified() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (!final_state_) {
    if (!laser_->connected()) {
      final_state_ = fail(Errc::device, last_error_.empty() ? "the link to the laser is lost" : last_error_);
    } else {
      const auto off = safety_.force_off(*laser_, "worker stopped");
      auto st = laser_->status();
      if (!off)
        final_state_ = tl::unexpected(off.error());
      else if (!st)
        final_state_ = tl::unexpected(st.error());
      else if (st->state == instruments::LaserState::emitting || st->state == instruments::LaserState::warmup)
        final_state_ = fail(Errc::safety, fmt::format("the laser still reports {} after the off command",
                                                      instruments::to_string(st->state)));
      else
        final_state_ = *st;
      laser_->disconnect();
    }
  }
  std::lock_guard lock(mutex_);
  for (auto& c : queue_) c.done.set_value(fail(Errc::cancelled, "laser worker stopped"));
  queue_.clear();
  return *final_state_;
}

std::future<Result<void>> LaserWorker::submit(LaserCommandKind kind, double value) {
  std::promise<Result<void>> p;
  auto f = p.get_future();
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= options_.queue_capacity) {
      p.set_value(fail(Errc::cancelled, stopping_ ? "laser worker stopped" : "laser command queue full"));
      return f;
    }
    queue_.push_back(Command{kind, value, std::move(p)});
  }
  wake_.notify_all();
  return f;
}

void LaserWorker::renew_lease() { lease_renew_ = true; }

std::shared_ptr<const LaserSnapshot> LaserWorker::snapshot() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

Result<void> LaserWorker::execute(const Command& c) {
  auto& l = *laser_;
  switch (c.kind) {
    case LaserCommandKind::set_power_mw: return l.set_power_mw(c.value);
    case LaserCommandKind::set_wavelength_nm: return l.set_wavelength_nm(c.value);
    case LaserCommandKind::arm: return l.arm();
    case LaserCommandKind::enable_emission: return safety_.request_emission(l);
    case LaserCommandKind::disable_emission: return safety_.force_off(l, "requested");
  }
  return fail(Errc::invalid_argument, "unknown laser command");
}

void LaserWorker::publish(const Result<instruments::LaserStatus>& status) {
  auto s = std::make_shared<LaserSnapshot>();
  if (status) s->status = *status;
  s->identity = laser_->identity();
  s->connected = laser_->connected();
  s->emission_requested = safety_.emission_requested();
  s->shutdown_reason = safety_.last_shutdown_reason();
  s->beats = static_cast<std::uint64_t>(safety_.beats());
  s->polls = ++polls_;
  std::lock_guard lock(mutex_);
  if (!status) last_error_ = status.error().message;
  s->last_error = last_error_;
  snapshot_ = std::move(s);
}

void LaserWorker::loop() {
  auto next_poll = std::chrono::steady_clock::now();
  for (;;) {
    std::deque<Command> batch;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, next_poll, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      batch.swap(queue_);
    }
    if (lease_renew_.exchange(false)) safety_.renew_lease();
    std::vector<std::pair<Command*, Result<void>>> done;
    for (auto& c : batch) {
      auto r = execute(c);
      if (!r) {
        std::lock_guard lock(mutex_);
        last_error_ = r.error().message;
      }
      // Any driver error while emission is requested switches it off.
      if (!r && safety_.emission_requested()) (void)safety_.force_off(*laser_, r.error().message);
      done.emplace_back(&c, std::move(r));
    }
    const auto now = std::chrono::steady_clock::now();
    if (done.empty() && now < next_poll) continue;
    // After commands, poll at once: a caller that waited for a result sees its effect.
    next_poll = std::max(next_poll + options_.poll_period, now);
    if (next_poll > now + options_.poll_period) next_poll = now + options_.poll_period;
    if (auto b = safety_.beat_if_due(*laser_); !b) (void)safety_.force_off(*laser_, b.error().message);
    auto st = laser_->status();
    (void)safety_.supervise(*laser_, st);
    publish(st);
    for (auto& [c, r] : done) c->done.set_value(std::move(r));
  }
}

}  // namespace ramanbench::core
