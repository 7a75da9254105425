// The series recorder (docs/architecture.md, "The series recorder": recording that must not drop frames
// uses a bounded ring with an explicit overflow flag). The acquisition thread pushes frames into a bounded
// single-producer/single-consumer ring and never waits for the disk; a writer thread owns
// the SeriesWriter and drains the ring. A full ring drops the frame, sets the overflow flag
// and records its sequence number; a writer error stops the recorder and the producer gets
// it from its next push.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "ramanbench/core/series/series_types.hpp"
#include "ramanbench/core/series/series_writer.hpp"

namespace ramanbench::core::series {

struct SeriesRecorderOptions {
  std::size_t ring_capacity = 4096;               // frames, the one being written included (2048 px: ~80 MiB)
  std::chrono::milliseconds flush_interval{500};  // flush collected frames at least this often
};

enum class PushOutcome { queued, dropped };

class SeriesRecorder {
 public:
  // `pixel_count` sizes the ring's slots (allocated here, never during the series).
  SeriesRecorder(std::unique_ptr<SeriesWriter> writer, std::size_t pixel_count, SeriesRecorderOptions options = {});
  ~SeriesRecorder();  // finish() if still running
  SeriesRecorder(const SeriesRecorder&) = delete;
  SeriesRecorder& operator=(const SeriesRecorder&) = delete;

  // Starts the writer thread.
  void start();

  // Producer side (one thread). Copies the frame into the ring without blocking: `queued`, or
  // `dropped` when the ring is full (overflow). Errors: the writer failed (its error, naming
  // the file), the frame has the wrong size, or the recorder is finished.
  Result<PushOutcome> push(const SeriesFrameView& frame);

  // Drains the ring, closes the writer and joins its thread. The stats, or the writer's error.
  // Idempotent (later calls return the same). Called from the producer's thread, like push().
  Result<SeriesStats> finish();

  [[nodiscard]] SeriesStats stats() const;  // any thread
  [[nodiscard]] bool overflowed() const { return overflow_.load(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  struct Slot {
    std::uint64_t seq = 0;
    double t_s = 0;
    std::vector<std::uint16_t> raw;
    std::vector<double> counts;
  };
  void consume();
  void set_error(Error e);

  std::unique_ptr<SeriesWriter> writer_;
  std::filesystem::path path_;
  std::size_t pixel_count_;
  SeriesRecorderOptions options_;
  std::vector<Slot> slots_;

  // Ring indices, counted up forever (slot = index % capacity). head_ is written by the
  // producer only, tail_ by the consumer only.
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<bool> consumer_sleeping_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> failed_{false};
  std::atomic<bool> overflow_{false};
  std::atomic<std::uint64_t> acquired_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> bytes_{0};
  std::atomic<std::size_t> max_fill_{0};

  mutable std::mutex mutex_;  // guards error_, dropped_ranges_, dropped_ and the wake-up
  std::condition_variable wake_;
  std::optional<Error> error_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> dropped_ranges_;
  std::uint64_t dropped_ = 0;

  std::thread thread_;
  bool started_ = false;
  std::optional<Result<SeriesStats>> finished_;
};

}  // namespace ramanbench::core::series
