// INS/GNSS reference path: the whole 300 s drive 0708 excerpt at 100 Hz (30 000 IMU samples,
// 1 200 RTK epochs) through alignment, mechanisation, covariance propagation and GNSS
// updates, producing every trajectory row. File parsing is outside the timed loop.
// BM_InsDrive300sScaleFactors is the same with the 21-state option (scale_factors = true).
#include <benchmark/benchmark.h>

#include <optional>

#include "ramanbench/calibration/ins/ins_pipeline.hpp"
#include "ramanbench/test_support.hpp"

namespace {

namespace ins = ramanbench::calibration::ins;

struct Drive {
  std::vector<ins::ImuRecord> imu;
  std::vector<ins::GnssEpoch> gnss;
};

const std::optional<Drive>& drive() {
  static const std::optional<Drive> d = []() -> std::optional<Drive> {
    const auto shared = ramanbench::test::shared_dir();
    if (!shared) return std::nullopt;
    const auto dir = *shared / "data/ins/rtklibexplorer_drive0708";
    auto imu = ins::read_imu_text(dir / "imu_drive0708_0-300s.txt");
    auto gnss = ins::read_rtklib_pos(dir / "gnss_drive0708_0-300s.pos");
    if (!imu || !gnss) return std::nullopt;
    return Drive{std::move(*imu), std::move(*gnss)};
  }();
  return d;
}

void run_drive(benchmark::State& state, const ins::InsConfig& cfg) {
  const auto& d = drive();
  if (!d) {
    state.SkipWithError("drive 0708 not found (RAMANBENCH_SHARED_DIR)");
    return;
  }
  for (auto _ : state) {
    auto run = ins::run_ins(d->imu, d->gnss, cfg, {});
    if (!run) {
      state.SkipWithError(run.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(run->rows.back().lat_rad);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(d->imu.size()));
}
void BM_InsDrive300s(benchmark::State& state) { run_drive(state, ins::InsConfig{}); }
BENCHMARK(BM_InsDrive300s)->Unit(benchmark::kMillisecond);

void BM_InsDrive300sScaleFactors(benchmark::State& state) {
  ins::InsConfig cfg;
  cfg.scale_factors = true;
  run_drive(state, cfg);
}
BENCHMARK(BM_InsDrive300sScaleFactors)->Unit(benchmark::kMillisecond);

}  // namespace
