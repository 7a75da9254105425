// The recorder's ring and writer thread. The ring is lock-free on the frame path: the
// producer publishes a filled slot by advancing head_, the consumer frees it by advancing
// tail_. The mutex is taken only to wake a sleeping consumer, on a drop, and on errors.
#include "ramanbench/core/series/series_recorder.hpp"

#include <fmt/core.h>

namespace ramanbench::core::series {

using Clock = std::chrono::steady_clock;

SeriesRecorder::SeriesRecorder(std::unique_ptr<SeriesWriter> writer, std::size_t pixel_count,
                               SeriesRecorderOptions options)
    : writer_(std::move(writer)), path_(writer_->path()), pixel_count_(pixel_count), options_(options) {
  if (options_.ring_capacity == 0) options_.ring_capacity = 1;
  slots_.resize(options_.ring_capacity);
  for (auto& s : slots_) {
    s.raw.reserve(pixel_count_);
    s.counts.reserve(pixel_count_);
  }
}

SeriesRecorder::~SeriesRecorder() { (void)finish(); }

void SeriesRecorder::start() {
  if (started_ || finished_) return;
  started_ = true;
  thread_ = std::thread([this] { consume(); });
}

void SeriesRecorder::set_error(Error e) {
  std::lock_guard lock(mutex_);
  if (!error_) error_ = std::move(e);
  failed_.store(true);
}

Result<PushOutcome> SeriesRecorder::push(const SeriesFrameView& frame) {
  if (finished_ || stopping_.load())
    return fail(Errc::invalid_argument, fmt::format("{}: series already finished", path_.string()));
  if (failed_.load()) {
    std::lock_guard lock(mutex_);
    return tl::unexpected(*error_);
  }
  if (frame.counts.size() != pixel_count_ || (!frame.raw.empty() && frame.raw.size() != pixel_count_))
    return fail(Errc::invalid_argument,
                fmt::format("{}: frame {} has {} counts and {} raw values, the series has {} pixels", path_.string(),
                            frame.seq, frame.counts.size(), frame.raw.size(), pixel_count_));
  acquired_.fetch_add(1, std::memory_order_relaxed);
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  const std::uint64_t tail = tail_.load(std::memory_order_acquire);
  const std::size_t capacity = slots_.size();
  if (head - tail >= capacity) {
    overflow_.store(true);
    std::lock_guard lock(mutex_);
    ++dropped_;
    if (!dropped_ranges_.empty() && dropped_ranges_.back().second + 1 == frame.seq)
      dropped_ranges_.back().second = frame.seq;
    else
      dropped_ranges_.emplace_back(frame.seq, frame.seq);
    return PushOutcome::dropped;
  }
  Slot& slot = slots_[head % capacity];
  slot.seq = frame.seq;
  slot.t_s = frame.t_s;
  slot.raw.assign(frame.raw.begin(), frame.raw.end());
  slot.counts.assign(frame.counts.begin(), frame.counts.end());
  head_.store(head + 1);  // seq_cst: ordered against the consumer's sleeping flag
  const auto fill = static_cast<std::size_t>(head + 1 - tail);
  if (fill > max_fill_.load(std::memory_order_relaxed)) max_fill_.store(fill, std::memory_order_relaxed);
  if (consumer_sleeping_.load()) {
    std::lock_guard lock(mutex_);
    wake_.notify_one();
  }
  return PushOutcome::queued;
}

void SeriesRecorder::consume() {
  auto last_progress = Clock::now();
  std::uint64_t last_written = writer_->frames_written();
  const auto note_progress = [&] {
    written_.store(writer_->frames_written());
    bytes_.store(writer_->bytes_written());
    if (writer_->frames_written() != last_written) {
      last_written = writer_->frames_written();
      last_progress = Clock::now();
    }
  };
  // Frames collected by the writer but not yet in the file are written at least every
  // flush_interval, so a slow series loses little on a crash.
  const auto flush_if_due = [&]() -> bool {
    if (writer_->pending_frames() == 0 || Clock::now() - last_progress < options_.flush_interval) return true;
    if (auto r = writer_->flush(); !r) {
      set_error(r.error());
      return false;
    }
    note_progress();
    last_progress = Clock::now();
    return true;
  };
  const std::size_t capacity = slots_.size();
  bool ok = true;
  while (ok) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail != head_.load(std::memory_order_acquire)) {
      const Slot& slot = slots_[tail % capacity];
      auto r = writer_->append(SeriesFrameView{slot.seq, slot.t_s, slot.raw, slot.counts});
      tail_.store(tail + 1, std::memory_order_release);
      if (!r) {
        set_error(r.error());
        ok = false;
        break;
      }
      note_progress();
      ok = flush_if_due();
      continue;
    }
    if (stopping_.load()) {
      if (tail != head_.load()) continue;  // a last frame raced the stop flag
      break;
    }
    ok = flush_if_due();
    if (!ok) break;
    std::unique_lock lock(mutex_);
    consumer_sleeping_.store(true);
    if (head_.load() == tail && !stopping_.load()) wake_.wait_for(lock, options_.flush_interval);
    consumer_sleeping_.store(false);
  }
  if (auto r = writer_->close(); !r && ok) set_error(r.error());
  written_.store(writer_->frames_written());
  bytes_.store(writer_->bytes_written());
}

Result<SeriesStats> SeriesRecorder::finish() {
  if (finished_) return *finished_;
  if (started_) {
    {
      std::lock_guard lock(mutex_);
      stopping_.store(true);
      wake_.notify_one();
    }
    thread_.join();
  } else {
    stopping_.store(true);
    if (auto r = writer_->close(); !r) set_error(r.error());
    written_.store(writer_->frames_written());
    bytes_.store(writer_->bytes_written());
  }
  std::lock_guard lock(mutex_);
  if (error_)
    finished_ = tl::unexpected(*error_);
  else
    finished_ = SeriesStats{};
  if (finished_->has_value()) {
    // Filled outside the lock below would re-lock; build it here from the same fields.
    SeriesStats& s = **finished_;
    s.frames_acquired = acquired_.load();
    s.frames_written = written_.load();
    s.frames_dropped = dropped_;
    s.dropped_ranges = dropped_ranges_;
    s.max_ring_fill = max_fill_.load();
    s.ring_capacity = slots_.size();
    s.bytes_written = bytes_.load();
  }
  return *finished_;
}

SeriesStats SeriesRecorder::stats() const {
  SeriesStats s;
  s.frames_acquired = acquired_.load();
  s.frames_written = written_.load();
  s.max_ring_fill = max_fill_.load();
  s.ring_capacity = slots_.size();
  s.bytes_written = bytes_.load();
  std::lock_guard lock(mutex_);
  s.frames_dropped = dropped_;
  s.dropped_ranges = dropped_ranges_;
  return s;
}

}  // namespace ramanbench::core::series
