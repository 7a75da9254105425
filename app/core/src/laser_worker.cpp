// The laser worker for the CLI and the batch runner (laser_worker.hpp).
#include "ramanbench/core/laser_worker.hpp"

namespace ramanbench::core {

LaserWorker::LaserWorker(std::unique_ptr<instruments::LaserSource> laser, instruments::Clock& clock,
                         LaserWorkerOptions options)
    : poller_(std::move(laser), clock, options), worker_(options.queue_capacity, TakeOrder::safety_first) {}

LaserWorker::~LaserWorker() { stop(); }

Result<void> LaserWorker::start() {
  if (auto c = poller_.connect(); !c) return c;
  worker_.start(*this);
  return {};
}

void LaserWorker::stop() { (void)stop_verified(); }

Result<instruments::LaserStatus> LaserWorker::stop_verified() {
  stopping_ = true;
  if (worker_.running())
    worker_.stop();  // finish() switches emission off on the worker thread
  else if (!final_state_)
    final_state_ = poller_.shut_down();  // never started: nothing else owns the laser
  for (auto& c : worker_.queue().take_all()) c.reply.cancel("laser worker stopped");
  return *final_state_;
}

std::future<Result<void>> LaserWorker::submit(LaserCommandKind kind, double value) {
  std::promise<Result<void>> p;
  auto f = p.get_future();
  LaserCommand c{kind, value, LaserReply(std::move(p))};
  if (stopping_) {
    c.reply.answer(fail(Errc::cancelled, "laser worker stopped"));
    return f;
  }
  if (auto refused = worker_.queue().try_push_or_return(std::move(c)).second)
    refused->reply.answer(fail(Errc::cancelled, "laser command queue full"));
  return f;
}

void LaserWorker::take_lease_renewal() {
  if (renew_.exchange(false, std::memory_order_relaxed)) poller_.renew_lease();
}

void LaserWorker::handle(LaserCommand& c) {
  take_lease_renewal();
  auto r = poller_.execute(c.kind, c.value);
  answered_.emplace_back(std::move(c.reply), std::move(r));
}

std::chrono::milliseconds LaserWorker::step(std::stop_token) {
  take_lease_renewal();
  const auto wait = poller_.step(!answered_.empty());
  answer_all();
  return wait;
}

void LaserWorker::answer_all() {
  for (auto& [reply, r] : answered_) reply.answer(std::move(r));
  answered_.clear();
}

void LaserWorker::finish() {
  answer_all();
  final_state_ = poller_.shut_down();
}

}  // namespace ramanbench::core
