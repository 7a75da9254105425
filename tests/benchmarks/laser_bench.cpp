// Laser benchmarks (measured, not asserted): command round trip through the Modbus laser
// driver over loopback TCP and over a pty (RTU), against the RBL-1 server in-process; and
// status polling at 50 Hz on its own thread while the benchmark thread does other work.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "ramanbench/instruments/laser_factory.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

namespace {

void round_trip(benchmark::State& state, bool rtu) {
  ModbusSimServer server{LaserSimConfig{}};
  std::string uri;
  if (rtu) {
    auto p = server.open_pty();
    if (!p) {
      state.SkipWithError("openpty failed");
      return;
    }
    uri = "modbus-rtu://" + *p + "?baud=115200&timeout_ms=500";
  } else {
    if (!server.listen_tcp("127.0.0.1", 0)) {
      state.SkipWithError("listen failed");
      return;
    }
    uri = "modbus-tcp://127.0.0.1:" + std::to_string(server.port());
  }
  server.start();
  auto laser = open_laser(uri, {});
  if (!laser || !(*laser)->connect()) {
    state.SkipWithError("connect failed");
    return;
  }
  const bool status = state.range(0) == 0;
  for (auto _ : state) {
    if (status) {
      auto s = (*laser)->status();  // one FC04 of IR0-IR7
      benchmark::DoNotOptimize(s);
    } else {
      auto h = (*laser)->heartbeat();  // one FC06 of HR5
      benchmark::DoNotOptimize(h);
    }
  }
  (*laser)->disconnect();
  server.stop();
}

void BM_LaserRoundTripTcp(benchmark::State& state) { round_trip(state, false); }
void BM_LaserRoundTripPty(benchmark::State& state) { round_trip(state, true); }

// A poller thread (the shape of app/core's LaserWorker, which this executable does not link)
// reads the status at 50 Hz over loopback TCP and publishes snapshots while this thread
// computes; reports the poll rate achieved and the cost of taking a snapshot, which must
// never wait on the device.
void BM_LaserStatusPolling50Hz(benchmark::State& state) {
  ModbusSimServer server{LaserSimConfig{}};
  if (!server.listen_tcp("127.0.0.1", 0)) {
    state.SkipWithError("listen failed");
    return;
  }
  server.start();
  auto laser = open_laser("modbus-tcp://127.0.0.1:" + std::to_string(server.port()), {});
  if (!laser || !(*laser)->connect()) {
    state.SkipWithError("connect failed");
    return;
  }
  std::mutex mutex;
  std::shared_ptr<const LaserStatus> latest;
  std::atomic<bool> stop{false};
  std::atomic<long> polls{0};
  std::thread poller([&] {
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
      next += std::chrono::milliseconds(20);
      if (auto s = (*laser)->status(); s) {
        auto snap = std::make_shared<const LaserStatus>(*s);
        std::lock_guard lock(mutex);
        latest = std::move(snap);
      }
      polls++;
      std::this_thread::sleep_until(next);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (auto _ : state) {
    std::shared_ptr<const LaserStatus> snap;
    {
      std::lock_guard lock(mutex);
      snap = latest;
    }
    benchmark::DoNotOptimize(snap);
    for (int i = 0; i < 1000; ++i) sink += std::sqrt(static_cast<double>(i));  // "other work"
  }
  benchmark::DoNotOptimize(sink);
  // Give the poller a measurable window even for short runs.
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(300))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop = true;
  poller.join();
  state.counters["polls_per_s"] = static_cast<double>(polls.load()) / seconds;
  (*laser)->disconnect();
  server.stop();
}

}  // namespace

BENCHMARK(BM_LaserRoundTripTcp)->Arg(0)->Arg(1)->ArgNames({"heartbeat"})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LaserRoundTripPty)->Arg(0)->Arg(1)->ArgNames({"heartbeat"})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LaserStatusPolling50Hz)->Unit(benchmark::kMicrosecond)->UseRealTime();
