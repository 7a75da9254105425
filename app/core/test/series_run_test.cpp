// run_series on simulated spectrometers: every frame of a series reaches the file with the
// device's metadata, a stop token ends it, a device fault stops it cleanly with what was
// taken on disk, and a folder that cannot take the file fails before the first exposure.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <atomic>
#include <thread>

#include "ramanbench/core/series/run_series.hpp"
#include "ramanbench/test_support.hpp"
#include "series_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::series;
using namespace std::chrono_literals;

namespace {

constexpr const char* k_uri = "sim:usb2000plus?sample=polystyrene&laser=785:100";

std::unique_ptr<instruments::Spectrometer> open_sim() {
  instruments::SpectrometerOpenOptions o;
  o.virtual_time = true;
  auto s = instruments::open_spectrometer(k_uri, o);
  EXPECT_TRUE(s) << s.error().what();
  return std::move(*s);
}

// A spectrometer that is unplugged after `good_frames` exposures, and counts every call.
class UnpluggedAfter final : public instruments::Spectrometer {
 public:
  UnpluggedAfter(std::unique_ptr<instruments::Spectrometer> inner, int good_frames)
      : inner_(std::move(inner)), left_(good_frames) {}
  [[nodiscard]] const instruments::SpectrometerIdentity& identity() const override { return inner_->identity(); }
  [[nodiscard]] std::size_t pixel_count() const override { return inner_->pixel_count(); }
  [[nodiscard]] const std::vector<double>& wavelength_coeffs() const override { return inner_->wavelength_coeffs(); }
  [[nodiscard]] instruments::IntegrationLimits integration_limits() const override {
    return inner_->integration_limits();
  }
  [[nodiscard]] instruments::Microseconds integration() const override { return inner_->integration(); }
  Result<void> set_integration(instruments::Microseconds t) override { return inner_->set_integration(t); }
  Result<void> set_averaging(int scans) override { return inner_->set_averaging(scans); }
  [[nodiscard]] int averaging() const override { return inner_->averaging(); }
  Result<instruments::SpectrumFrame> acquire(const instruments::AcquireOptions& o, std::stop_token stop) override {
    ++acquires;
    if (left_-- <= 0) return fail(Errc::device, "usb://2457:101e: device unplugged (LIBUSB_ERROR_NO_DEVICE)");
    return inner_->acquire(o, stop);
  }
  [[nodiscard]] std::optional<double> excitation_nm() const override { return inner_->excitation_nm(); }
  Result<void> reconnect() override { return inner_->reconnect(); }
  [[nodiscard]] std::uint64_t bad_frames() const override { return inner_->bad_frames(); }
  std::atomic<int> acquires{0};

 private:
  std::unique_ptr<instruments::Spectrometer> inner_;
  int left_;
};

class RunSeriesFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(RunSeriesFormats, EveryFrameReachesTheFileWithTheDevicesMetadata) {
  ramanbench::test::TempDir dir;
  auto dev = open_sim();
  ASSERT_TRUE(dev);
  const auto path = dir / GetParam();
  auto r = run_series(*dev, {.frames = 3000, .integration = 1ms, .out = path, .power_mw = 100.0});
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_EQ(r->stop_reason, "frames");
  EXPECT_EQ(r->stats.frames_acquired, 3000u);
  EXPECT_EQ(r->stats.frames_written + r->stats.frames_dropped, 3000u);

  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_EQ(c->frames(), r->stats.frames_written);
  EXPECT_EQ(c->meta.instrument, dev->identity().vendor + " " + dev->identity().model);
  EXPECT_EQ(c->meta.serial, dev->identity().serial);
  EXPECT_EQ(c->meta.integration_ms, 1.0);
  EXPECT_EQ(c->meta.power_mw, 100.0);
  EXPECT_EQ(c->meta.excitation_nm, dev->excitation_nm());
  EXPECT_EQ(c->meta.x, dev->wavelengths_nm());
  EXPECT_EQ(c->meta.x.size(), 2048u);
  EXPECT_EQ(c->meta.start_time_utc.size(), 24u) << c->meta.start_time_utc;  // 2026-12-14T22:31:05.123Z
  EXPECT_EQ(c->meta.start_time_utc.back(), 'Z');
  // Sequence numbers rise, timestamps never go back, the data look like a spectrum.
  for (std::size_t i = 1; i < c->frames(); ++i) {
    ASSERT_GT(c->seq[i], c->seq[i - 1]);
    ASSERT_GE(c->t_s[i], c->t_s[i - 1]);
  }
  double peak = 0;
  for (double v : c->counts) peak = std::max(peak, v);
  EXPECT_GT(peak, 100.0);
  if (!c->raw.empty()) {
    // counts are the raw frame as doubles (no averaging, no corrections asked for)
    for (std::size_t i = 0; i < 2048; ++i) ASSERT_EQ(c->counts[i], static_cast<double>(c->raw[i])) << i;
  }
}

TEST_P(RunSeriesFormats, StopTokenEndsASeriesOfUnboundedDuration) {
  ramanbench::test::TempDir dir;
  auto dev = open_sim();
  ASSERT_TRUE(dev);
  std::stop_source stop;
  std::jthread stopper;
  UnpluggedAfter counting(std::move(dev), 1'000'000);
  // Stop from another thread once a few hundred exposures have happened.
  stopper = std::jthread([&](std::stop_token own) {
    while (!own.stop_requested() && counting.acquires.load() < 300) std::this_thread::yield();
    stop.request_stop();
  });
  auto r = run_series(counting, {.duration = std::chrono::hours(1), .integration = 1ms, .out = dir / GetParam()},
                      stop.get_token());
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_EQ(r->stop_reason, "cancelled");
  EXPECT_GE(r->stats.frames_acquired, 299u);
  auto c = read_series(dir / GetParam());
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_EQ(c->frames(), r->stats.frames_written);
}

TEST_P(RunSeriesFormats, UnpluggedDeviceStopsCleanlyAndKeepsEveryFrameTaken) {
  ramanbench::test::TempDir dir;
  UnpluggedAfter dev(open_sim(), 250);
  const auto path = dir / GetParam();
  auto r = run_series(dev, {.frames = 1000, .integration = 1ms, .out = path, .recorder = {.ring_capacity = 1024}});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::device);
  EXPECT_NE(r.error().message.find("device unplugged"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(path.string() + " keeps 250"), std::string::npos) << r.error().message;
  EXPECT_EQ(dev.acquires.load(), 251);  // no retries hammering a device that is gone
  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  ASSERT_EQ(c->frames(), 250u);
  for (std::size_t i = 0; i < 250; ++i) ASSERT_EQ(c->seq[i], i);
}

TEST_P(RunSeriesFormats, FolderNotWritableFailsBeforeTheFirstExposure) {
  ramanbench::test::TempDir dir;
  const auto locked = dir / "locked";
  std::filesystem::create_directory(locked);
  ASSERT_EQ(chmod(locked.c_str(), 0555), 0);
  const auto path = locked / GetParam();
  auto [rc, message] = ramanbench::core::series::test::run_in_child_capture([&](int fd) {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) return 10;  // root ignores 0555
    UnpluggedAfter dev(open_sim(), 1'000'000);
    auto r = run_series(dev, {.frames = 10, .integration = 1ms, .out = path});
    if (r) return 11;
    if (dev.acquires.load() != 0) return 12;
    ramanbench::core::series::test::write_to(fd, r.error().what());
    return 0;
  });
  ASSERT_EQ(rc, 0) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("Permission denied"), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(Formats, RunSeriesFormats, ::testing::Values("series.h5", "series.csv"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(std::string_view(p.param).ends_with(".h5") ? "Hdf5" : "Csv");
                         });

TEST(RunSeries, BadOptionsAreRefusedWithoutTouchingTheDisk) {
  ramanbench::test::TempDir dir;
  UnpluggedAfter dev(open_sim(), 1'000'000);
  auto none = run_series(dev, {.out = dir / "a.h5"});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("frames or a duration"), std::string::npos);
  auto ext = run_series(dev, {.frames = 1, .out = dir / "a.txt"});
  ASSERT_FALSE(ext);
  EXPECT_NE(ext.error().message.find("a.txt"), std::string::npos) << ext.error().message;
  auto slow = run_series(dev, {.frames = 1, .integration = std::chrono::hours(1), .out = dir / "a.h5"});
  ASSERT_FALSE(slow);
  EXPECT_EQ(dev.acquires.load(), 0);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
