// The series recorder: a writer held back on purpose overflows the ring, and the stats name
// exactly the dropped sequence numbers while the file holds the others intact; a writer
// error reaches the producer's next push and finish(); a long run accounts for every frame.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <mutex>
#include <set>

#include "ramanbench/core/series/series_recorder.hpp"
#include "ramanbench/test_support.hpp"
#include "series_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::series;
using ramanbench::core::series::test::known_frame;
using ramanbench::core::series::test::known_metadata;

namespace {

constexpr std::size_t k_pixels = 32;
constexpr auto k_patience = std::chrono::seconds(60);  // a loaded machine, never a timing assertion

// The test seam: a writer that holds every append until released and can fail at its n-th
// append (0-based); it forwards to a real writer, so the file is checked too.
class GatedWriter final : public SeriesWriter {
 public:
  explicit GatedWriter(std::unique_ptr<SeriesWriter> inner, std::optional<int> fail_at = {})
      : inner_(std::move(inner)), fail_at_(fail_at) {}

  Result<void> append(const SeriesFrameView& f) override {
    int index = 0;
    {
      std::unique_lock lock(m_);
      index = entered_++;
      cv_.notify_all();
      cv_.wait(lock, [&] { return open_; });
    }
    if (fail_at_ && index == *fail_at_)
      return fail(Errc::io_error, inner_->path().string() + ": write failed: No space left on device");
    auto r = inner_->append(f);
    std::lock_guard lock(m_);
    ++done_;
    cv_.notify_all();
    return r;
  }
  Result<void> flush() override { return inner_->flush(); }
  Result<void> close() override { return inner_->close(); }
  [[nodiscard]] const std::filesystem::path& path() const override { return inner_->path(); }
  [[nodiscard]] std::uint64_t frames_written() const override { return inner_->frames_written(); }
  [[nodiscard]] std::uint64_t bytes_written() const override { return inner_->bytes_written(); }
  [[nodiscard]] std::uint64_t pending_frames() const override { return inner_->pending_frames(); }
  [[nodiscard]] std::uint64_t next_sequence() const override { return inner_->next_sequence(); }
  [[nodiscard]] const std::optional<SeriesContinuation>& continuation() const override {
    return inner_->continuation();
  }

  bool wait_entered(int n) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, k_patience, [&] { return entered_ >= n; });
  }
  bool wait_done(int n) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, k_patience, [&] { return done_ >= n; });
  }
  void release() {
    std::lock_guard lock(m_);
    open_ = true;
    cv_.notify_all();
  }

 private:
  std::unique_ptr<SeriesWriter> inner_;
  std::optional<int> fail_at_;
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
  int entered_ = 0;
  int done_ = 0;
};

std::unique_ptr<SeriesWriter> real_writer(const std::filesystem::path& path, std::size_t block = 4) {
  auto f = series_format_from_path(path);
  auto w = open_series_writer(*f, path, known_metadata(k_pixels), {.block_frames = block});
  EXPECT_TRUE(w) << w.error().what();
  return std::move(*w);
}

void expect_file_holds(const std::filesystem::path& path, const std::vector<std::uint64_t>& seqs) {
  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  ASSERT_EQ(c->seq, seqs);
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    const auto f = known_frame(seqs[i], k_pixels);
    ASSERT_EQ(std::memcmp(&c->counts[i * k_pixels], f.counts.data(), k_pixels * sizeof(double)), 0)
        << "seq " << seqs[i];
    ASSERT_EQ(std::memcmp(&c->t_s[i], &f.t_s, sizeof(double)), 0) << "seq " << seqs[i];
    if (!c->raw.empty()) {
      ASSERT_EQ(std::memcmp(&c->raw[i * k_pixels], f.raw.data(), k_pixels * sizeof(std::uint16_t)), 0)
          << "seq " << seqs[i];
    }
  }
}

class SeriesRecorderFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(SeriesRecorderFormats, SlowWriterOverflowsTheRingAndTheStatsNameEveryDroppedFrame) {
  ramanbench::test::TempDir dir;
  const auto path = dir / GetParam();
  auto gated = std::make_unique<GatedWriter>(real_writer(path));
  GatedWriter* gate = gated.get();
  SeriesRecorder rec(std::move(gated), k_pixels, {.ring_capacity = 8});
  rec.start();

  // Frame 0 is taken by the writer thread and held there; its slot stays in use until the
  // writer has copied it, so 7 slots are free.
  ASSERT_EQ(rec.push(known_frame(0, k_pixels).view()).value(), PushOutcome::queued);
  ASSERT_TRUE(gate->wait_entered(1));
  // 1..7 fill the ring; 8..40 find it full and are dropped without waiting.
  for (std::uint64_t s = 1; s <= 40; ++s) {
    auto r = rec.push(known_frame(s, k_pixels).view());
    ASSERT_TRUE(r) << r.error().what();
    EXPECT_EQ(*r, s <= 7 ? PushOutcome::queued : PushOutcome::dropped) << "seq " << s;
  }
  EXPECT_TRUE(rec.overflowed());
  auto mid = rec.stats();
  EXPECT_EQ(mid.frames_acquired, 41u);
  EXPECT_EQ(mid.frames_dropped, 33u);
  EXPECT_EQ(mid.max_ring_fill, 8u);
  ASSERT_EQ(mid.dropped_ranges.size(), 1u);
  EXPECT_EQ(mid.dropped_ranges[0].first, 8u);
  EXPECT_EQ(mid.dropped_ranges[0].second, 40u);

  // Once the writer catches up the ring takes frames again.
  gate->release();
  ASSERT_TRUE(gate->wait_done(8));
  for (std::uint64_t s = 41; s <= 45; ++s)
    ASSERT_EQ(rec.push(known_frame(s, k_pixels).view()).value(), PushOutcome::queued);
  auto done = rec.finish();
  ASSERT_TRUE(done) << done.error().what();
  EXPECT_EQ(done->frames_acquired, 46u);
  EXPECT_EQ(done->frames_written, 13u);
  EXPECT_EQ(done->frames_dropped, 33u);
  std::vector<std::uint64_t> want_dropped;
  for (std::uint64_t s = 8; s <= 40; ++s) want_dropped.push_back(s);
  EXPECT_EQ(dropped_sequence_numbers(*done), want_dropped);
  EXPECT_EQ(done->bytes_written, std::filesystem::file_size(path));

  std::vector<std::uint64_t> kept;
  for (std::uint64_t s = 0; s <= 7; ++s) kept.push_back(s);
  for (std::uint64_t s = 41; s <= 45; ++s) kept.push_back(s);
  expect_file_holds(path, kept);
}

TEST_P(SeriesRecorderFormats, WriterErrorStopsTheRecorderAndReachesTheProducer) {
  ramanbench::test::TempDir dir;
  const auto path = dir / GetParam();
  auto gated = std::make_unique<GatedWriter>(real_writer(path, 1), 5);
  gated->release();
  SeriesRecorder rec(std::move(gated), k_pixels, {.ring_capacity = 4});
  rec.start();
  std::optional<Error> seen;
  // Push until the producer hears of the failure (bounded, so a bug cannot hang the test).
  for (std::uint64_t s = 0; s < 10'000'000 && !seen; ++s) {
    auto r = rec.push(known_frame(s, k_pixels).view());
    if (!r) seen = r.error();
  }
  ASSERT_TRUE(seen);
  EXPECT_NE(seen->message.find(path.string()), std::string::npos) << seen->message;
  EXPECT_NE(seen->message.find("No space left on device"), std::string::npos) << seen->message;
  auto done = rec.finish();
  ASSERT_FALSE(done);
  EXPECT_EQ(done.error().message, seen->message);
  EXPECT_FALSE(rec.push(known_frame(0, k_pixels).view()));
  // Everything handed to the writer before the failing append is on disk: the first five
  // frames that were not dropped.
  const auto dropped = dropped_sequence_numbers(rec.stats());
  const std::set<std::uint64_t> dropped_set(dropped.begin(), dropped.end());
  std::vector<std::uint64_t> kept;
  for (std::uint64_t s = 0; kept.size() < 5; ++s)
    if (!dropped_set.count(s)) kept.push_back(s);
  expect_file_holds(path, kept);
}

TEST_P(SeriesRecorderFormats, EveryFrameIsWrittenOrReportedDropped) {
  ramanbench::test::TempDir dir;
  const auto path = dir / GetParam();
  SeriesRecorder rec(real_writer(path, 64), k_pixels, {.ring_capacity = 256});
  rec.start();
  constexpr std::uint64_t n = 5000;
  for (std::uint64_t s = 0; s < n; ++s) ASSERT_TRUE(rec.push(known_frame(s, k_pixels).view()));
  auto done = rec.finish();
  ASSERT_TRUE(done) << done.error().what();
  EXPECT_EQ(done->frames_acquired, n);
  EXPECT_EQ(done->frames_written + done->frames_dropped, n);
  EXPECT_LE(done->max_ring_fill, 256u);
  const auto dropped = dropped_sequence_numbers(*done);
  const std::set<std::uint64_t> dropped_set(dropped.begin(), dropped.end());
  std::vector<std::uint64_t> kept;
  for (std::uint64_t s = 0; s < n; ++s)
    if (!dropped_set.count(s)) kept.push_back(s);
  expect_file_holds(path, kept);
}

INSTANTIATE_TEST_SUITE_P(Formats, SeriesRecorderFormats, ::testing::Values("series.h5", "series.csv"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(std::string_view(p.param).ends_with(".h5") ? "Hdf5" : "Csv");
                         });

TEST(SeriesRecorder, RejectsAFrameOfTheWrongSizeWithoutCountingIt) {
  ramanbench::test::TempDir dir;
  SeriesRecorder rec(real_writer(dir / "s.csv"), k_pixels);
  rec.start();
  auto r = rec.push(known_frame(0, k_pixels + 1).view());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  auto done = rec.finish();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->frames_acquired, 0u);
}

}  // namespace
