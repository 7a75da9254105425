// DeviceBench over the real workers: the sim:laser register model behind a fake Modbus link
// (the test reaches its interlock) and sim:wasatch-785 with a polystyrene sample coupled to
// that laser. Arming rules, STOP during a hung acquisition, interlock, lease, streaming,
// dark, processing against the pipeline, calibration runs and lambda_opt clamping.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <fmt/core.h>
#include <unistd.h>

#include "ramanbench/bench_fixtures.hpp"
#include "ramanbench/test_support.hpp"
#include "ramanbench/instruments/device_catalog.hpp"
#include "ramanbench/core/bench/spectrum_processing.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace core = ramanbench::core;
namespace cmd = ramanbench::core::cmd;
namespace bench = ramanbench::core::bench;
namespace spectra = ramanbench::spectra;
using namespace ramanbench::bench_test;

namespace {

// The source tree's assets/, as the test binaries find it.
std::filesystem::path assets_dir() { return ramanbench::test::source_assets_dir(); }
const std::filesystem::path k_assets = assets_dir();

struct Rig {
  std::shared_ptr<ramanbench::instruments::FakeLaserLink> link = make_link();
  std::shared_ptr<HangGate> gate = std::make_shared<HangGate>();
  std::unique_ptr<bench::DeviceBench> bench;

  explicit Rig(double integration_ms = 20, std::chrono::milliseconds lease = 1000ms, bool laser = true,
               std::filesystem::path results = {}) {
    bench::DeviceBenchOptions o;
    o.profile_dir = k_assets / "devices";
    o.reference_standards_json = k_assets / "calibration/reference_standards.json";
    if (!results.empty()) o.batch_results_root = results;
    o.open_laser = fake_link_opener(link);
    o.open_spectrometer = hanging_opener(gate);
    o.laser_worker.lease = lease;
    o.integration_ms = integration_ms;
    if (laser) o.laser_uri = "sim:laser";
    o.spectrometer_uri = "sim:wasatch-785?sample=polystyrene";
    bench = std::make_unique<bench::DeviceBench>(o);
  }
  ~Rig() {
    gate->release();  // a hung acquisition ends, so the worker can join
  }
  [[nodiscard]] core::StatusSnapshot status() const { return *bench->latest_status(); }
  [[nodiscard]] const core::LaserStatus laser() const { return status().device.laser; }
  bool connected() {
    return wait_until([&] {
      const auto s = status();
      return s.device.laser.connection == core::Connection::connected &&
             s.device.laser.state != core::LaserState::unknown &&
             s.device.spectrometer.connection == core::Connection::connected;
    });
  }
  // Keeps the lease alive while waiting, as the frame loop does.
  template <class Pred>
  bool wait(Pred p, std::chrono::milliseconds timeout = 10000ms) {
    return wait_until(
        [&] {
          bench->renew_lease();
          return p();
        },
        timeout);
  }
  [[nodiscard]] std::size_t log_count(std::string_view text) const {
    std::size_t n = 0;
    for (const auto& l : status().log) n += l.text.find(text) != std::string::npos ? 1 : 0;
    return n;
  }
  bool log_has(std::string_view text) const {
    for (const auto& l : status().log)
      if (l.text.find(text) != std::string::npos) return true;
    return false;
  }
  void emit(double power_mw = 100) {
    bench->submit(cmd::SetPower{power_mw});
    bench->submit(cmd::Arm{});
    ASSERT_TRUE(wait([&] { return laser().operator_armed && laser().state == core::LaserState::armed; }));
    bench->submit(cmd::SetEmission{true});
    ASSERT_TRUE(wait([&] { return laser().state == core::LaserState::emitting; })) << laser().fault_text;
  }
  std::shared_ptr<const core::SpectrumSnapshot> single() {
    const auto before = bench->spectra_published();
    bench->submit(cmd::AcquireSingle{});
    EXPECT_TRUE(wait([&] { return bench->spectra_published() > before; }));
    return bench->latest_spectrum();
  }
};

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

}  // namespace

TEST(DeviceBench, EmissionNeedsTheOperatorsArmAndDisarmSwitchesItOff) {
  Rig r;
  ASSERT_TRUE(r.connected());
  EXPECT_EQ(r.laser().interlock, core::InterlockState::closed);
  r.bench->submit(cmd::SetPower{100});
  r.bench->submit(cmd::SetEmission{true});  // not armed by the operator
  ASSERT_TRUE(r.wait([&] { return r.log_has("emission refused: not armed"); }));
  EXPECT_FALSE(device_emitting(*r.link));
  r.emit();
  EXPECT_TRUE(device_emitting(*r.link));
  EXPECT_TRUE(r.laser().operator_armed);
  r.bench->submit(cmd::Disarm{});
  ASSERT_TRUE(r.wait([&] { return !device_emitting(*r.link); }));
  ASSERT_TRUE(r.wait([&] { return r.laser().state != core::LaserState::emitting && !r.laser().operator_armed; }));
  r.bench->submit(cmd::SetEmission{true});  // disarmed again: refused
  std::this_thread::sleep_for(100ms);       // give a wrong enable the chance to happen
  EXPECT_FALSE(device_emitting(*r.link));
}

TEST(DeviceBench, StopSwitchesTheLaserOffWhileTheSpectrometerHangs) {
  Rig r;
  ASSERT_TRUE(r.connected());
  r.emit();
  r.gate->hang = 10s;
  r.bench->submit(cmd::SetLive{true});
  ASSERT_TRUE(r.wait([&] { return r.gate->hung.load() == 1; }));
  r.bench->submit(cmd::Stop{});
  // Off while the acquisition is still hung: the laser path never waits for the spectrometer.
  ASSERT_TRUE(r.wait([&] { return !device_emitting(*r.link); }, 5000ms));
  EXPECT_EQ(r.gate->hung.load(), 1) << "the laser went off only after the hang ended";
  ASSERT_TRUE(r.wait([&] { return r.laser().state != core::LaserState::emitting; }, 5000ms));
  EXPECT_FALSE(r.laser().operator_armed);
  EXPECT_EQ(r.gate->hung.load(), 1);
  r.gate->release();
  ASSERT_TRUE(r.wait([&] { return !r.status().device.spectrometer.live; }));
}

TEST(DeviceBench, OpenInterlockSwitchesEmissionOffAndIsShown) {
  Rig r;
  ASSERT_TRUE(r.connected());
  r.emit();
  {
    std::lock_guard lock(r.link->mutex);
    r.link->device.set_interlock_closed(false);
  }
  ASSERT_TRUE(r.wait([&] { return r.laser().interlock == core::InterlockState::open; }));
  ASSERT_TRUE(r.wait([&] { return !device_emitting(*r.link); }));
  const auto l = r.laser();
  EXPECT_NE(l.state, core::LaserState::emitting);
  EXPECT_NE(l.state, core::LaserState::warmup);
  EXPECT_EQ(l.actual_power_mw, 0.0);
}

TEST(DeviceBench, TheLaserGoesOffWhenTheFrameLoopStopsRenewingTheLease) {
  Rig r(20, 300ms);
  ASSERT_TRUE(r.connected());
  r.emit();
  // No more renew_lease(): the GUI has gone away.
  ASSERT_TRUE(wait_until([&] { return !device_emitting(*r.link); }));
  ASSERT_TRUE(wait_until([&] { return r.laser().state != core::LaserState::emitting; }));
}

TEST(DeviceBench, LiveStreamingAt100SpectraPerSecondPublishesTheLatest) {
  Rig r(10);
  ASSERT_TRUE(r.connected());
  r.bench->submit(cmd::SetLive{true});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(r.wait([&] { return r.bench->spectra_published() >= 100; }, 30000ms));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ MEASURED ] 100 spectra in %.2f s (%.1f spectra/s, goal 100), device-reported %.1f/s\n", s, 100 / s,
              r.status().device.spectrometer.achieved_rate_hz);
  r.bench->submit(cmd::SetLive{false});
  ASSERT_TRUE(r.wait([&] { return !r.status().device.spectrometer.live; }));
  std::this_thread::sleep_for(50ms);  // a frame already being acquired may still land
  const auto latest = r.bench->latest_spectrum();
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->sequence, r.bench->spectra_published()) << "the mailbox holds the newest spectrum";
  EXPECT_EQ(latest->y.size(), 1024u);
  EXPECT_NEAR(latest->integration_ms, 10.0, 0.01);
  EXPECT_GT(r.status().device.spectrometer.achieved_rate_hz, 0.0);
}

TEST(DeviceBench, TakeDarkThenSubtractionRemovesTheDarkLevel) {
  Rig r(50, 1000ms, false);  // no laser: every frame is dark
  ASSERT_TRUE(wait_until([&] { return r.status().device.spectrometer.connection == core::Connection::connected; }));
  r.bench->submit(cmd::SetDarkSubtraction{true});  // refused: no dark yet
  ASSERT_TRUE(wait_until([&] { return r.log_has("take a dark first"); }));
  r.bench->submit(cmd::TakeDark{});
  ASSERT_TRUE(wait_until([&] { return r.status().device.spectrometer.has_dark; }));
  const auto raw = r.single();
  ASSERT_TRUE(raw);
  EXPECT_FALSE(raw->dark_subtracted);
  ASSERT_EQ(raw->dark.size(), raw->y.size());
  const double dark_level = mean(raw->dark);
  EXPECT_GT(dark_level, 100.0) << "the detector's offset and dark current";
  EXPECT_NEAR(mean(raw->y), dark_level, 0.05 * dark_level) << "laser off: a frame is another dark";
  r.bench->submit(cmd::SetDarkSubtraction{true});
  ASSERT_TRUE(wait_until([&] { return r.status().device.spectrometer.dark_subtraction; }));
  const auto sub = r.single();
  EXPECT_TRUE(sub->dark_subtracted);
  EXPECT_EQ(sub->dark, raw->dark);
  EXPECT_LT(std::abs(mean(sub->y)), 0.02 * dark_level) << "dark subtracted: only noise is left";
}

TEST(DeviceBench, ProcessingEqualsTheSpectraPipelineOnTheSameFrame) {
  Rig r(50);
  ASSERT_TRUE(r.connected());
  r.emit(50);  // well below saturation, so the bands keep their relative heights
  core::ProcessingSettings ps;
  ps.peak_threshold_sigma = 10;
  r.bench->submit(cmd::SetProcessing{ps});
  ASSERT_TRUE(r.wait([&] { return r.status().processing == ps; }));
  const auto snap = r.single();
  ASSERT_TRUE(snap);
  spectra::Spectrum in;
  in.x = snap->x;
  in.y = snap->y;
  auto ref = spectra::run_pipeline(in, bench::pipeline_config(ps));
  ASSERT_TRUE(ref) << ref.error().message;
  EXPECT_EQ(snap->baseline, ref->baseline);
  EXPECT_EQ(snap->corrected, ref->corrected);
  EXPECT_EQ(snap->baseline_iterations, ref->baseline_info.iterations);
  EXPECT_EQ(snap->baseline_convergence, ref->baseline_info.tol_history);
  std::vector<double> expected;
  for (const auto& p : ref->peaks)
    if (p.snr >= ps.peak_threshold_sigma) expected.push_back(p.position);
  std::vector<double> got;
  for (const auto& p : snap->peaks) got.push_back(p.x);
  EXPECT_EQ(got, expected);
  // And the strongest peak is polystyrene's ring breathing band at 1001.4 cm-1 (ASTM E1840).
  ASSERT_FALSE(snap->peaks.empty());
  const auto best =
      *std::max_element(snap->peaks.begin(), snap->peaks.end(), [](auto& a, auto& b) { return a.y < b.y; });
  ASSERT_TRUE(snap->excitation_nm);
  const double nm = spectra::evaluate_polynomial(snap->wavelength_coeffs, best.x);
  EXPECT_NEAR(spectra::raman_shift_cm1(nm, *snap->excitation_nm), 1001.4, 6.0);
}

TEST(DeviceBench, TheSampleShowsRamanOnlyWhileTheLaserEmits) {
  Rig r(100);
  ASSERT_TRUE(r.connected());
  core::ProcessingSettings ps;
  r.bench->submit(cmd::SetProcessing{ps});
  const auto off = r.single();
  r.emit(200);
  const auto on = r.single();
  ASSERT_TRUE(off && on);
  const double peak_off = *std::max_element(off->corrected.begin(), off->corrected.end());
  const double peak_on = *std::max_element(on->corrected.begin(), on->corrected.end());
  EXPECT_GT(peak_on, 10 * std::max(peak_off, 1.0));
}

TEST(DeviceBench, ApplyLambdaOptIsClampedToTheLasersRangeWithAWarning) {
  Rig r;
  ASSERT_TRUE(r.connected());
  EXPECT_DOUBLE_EQ(r.laser().max_wavelength_nm, 800.0);
  r.bench->submit(cmd::ApplyLambdaOpt{912.5});
  ASSERT_TRUE(r.wait([&] { return r.log_has("lambda_opt applied"); }));
  EXPECT_TRUE(r.log_has("912.500 nm is outside the laser's 770.000..800.000 nm: 800.000 nm set"));
  EXPECT_DOUBLE_EQ(r.laser().wavelength_setpoint_nm, 800.0);
  ASSERT_TRUE(r.wait([&] { return std::abs(r.laser().actual_wavelength_nm - 800.0) < 0.01; }));
  r.bench->submit(cmd::ApplyLambdaOpt{780.241});
  ASSERT_TRUE(r.wait([&] { return r.laser().wavelength_setpoint_nm == 780.241; }));
}

TEST(DeviceBench, ConnectFailureIsOneLineAndNothingElseStops) {
  Rig r;
  ASSERT_TRUE(r.connected());
  EXPECT_EQ(r.status().device.connection, core::Connection::connected);
  EXPECT_EQ(r.status().device.uri, "sim:laser, sim:wasatch-785?sample=polystyrene");
  r.bench->submit(cmd::Connect{"sim:usb9999"});
  ASSERT_TRUE(r.wait([&] { return r.status().device.spectrometer.connection == core::Connection::failed; }));
  const auto e = r.status().device.error;
  EXPECT_NE(e.find("sim:usb9999"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_EQ(r.laser().connection, core::Connection::connected);
}

TEST(DeviceBench, CalibrationRunsInTheBackgroundWithProgressAndTraces) {
  Rig r;
  r.bench->submit(cmd::StartCalibration{(k_assets / "trajectories/drive0708_0-300s.csv").string(),
                                        (k_assets / "scenarios/butterfly_drive0708.toml").string()});
  ASSERT_TRUE(r.wait([&] { return r.log_has("calibration run started"); }));
  ASSERT_TRUE(r.wait([&] { return !r.status().calibration.running; }, 120000ms));
  const auto c = r.status().calibration;
  std::printf("[ MEASURED ] calibration: %s; lambda_opt %.6f +- %.2g nm; %s\n", c.stage.c_str(),
              c.lambda_opt_nm.value_or(0.0), c.lambda_sigma_nm, c.verdict.c_str());
  EXPECT_EQ(c.progress, 1.0) << c.stage << " " << c.error;
  ASSERT_TRUE(c.lambda_opt_nm);
  EXPECT_NEAR(*c.lambda_opt_nm, 780.241, 1.0);
  EXPECT_GT(c.lambda_sigma_nm, 0.0);
  EXPECT_FALSE(c.verdict.empty());
  ASSERT_EQ(c.parameters.size(), 12u);
  for (const auto& p : c.parameters) {
    ASSERT_FALSE(p.estimate.empty()) << p.name;
    EXPECT_EQ(p.estimate.size(), p.sigma.size());
    EXPECT_LE(p.estimate.size(), bench::CalibrationService::k_max_trace_points + 1);
    EXPECT_TRUE(p.truth.has_value()) << p.name;
  }
  EXPECT_EQ(c.parameters.back().name, "bias_rad_s");
  EXPECT_LT(c.parameters.back().sigma.back(), c.parameters.back().sigma.front()) << "the bias sigma shrinks";
}

TEST(DeviceBench, CalibrationCancelAndBadInput) {
  Rig r;
  r.bench->submit(
      cmd::StartCalibration{"/nonexistent/t.csv", (k_assets / "scenarios/butterfly_drive0708.toml").string()});
  ASSERT_TRUE(r.wait([&] { return !r.status().calibration.error.empty(); }));
  EXPECT_NE(r.status().calibration.error.find("/nonexistent/t.csv"), std::string::npos) << r.status().calibration.error;
  EXPECT_FALSE(r.status().calibration.running);
  // The cancel is honoured at the next stage boundary; a run (tens of ms) may still finish
  // first on a loaded machine, so a few attempts are allowed and one must end cancelled.
  bool cancelled = false;
  for (int attempt = 0; attempt < 5 && !cancelled; ++attempt) {
    const auto started = r.log_count("calibration run started");
    r.bench->submit(cmd::StartCalibration{(k_assets / "trajectories/drive0708_0-300s.csv").string(),
                                          (k_assets / "scenarios/butterfly_drive0708.toml").string()});
    r.bench->submit(cmd::CancelCalibration{});
    ASSERT_TRUE(r.wait(
        [&] {
          const auto c = r.status().calibration;
          return r.log_count("calibration run started") > started && !c.running &&
                 (c.stage == "cancelled" || c.progress == 1.0);
        },
        120000ms));
    cancelled = r.status().calibration.stage == "cancelled";
  }
  ASSERT_TRUE(cancelled);
  EXPECT_FALSE(r.status().calibration.running);
  EXPECT_FALSE(r.status().calibration.lambda_opt_nm) << "a cancelled run publishes no result";
}

TEST(DeviceBench, DiscoveryListsTheSimulatorsAndWhatIsAttached) {
  Rig r;
  r.bench->submit(cmd::RefreshInstruments{});
  ASSERT_TRUE(r.wait([&] { return r.log_has("discovery:"); }));
  const auto list = r.status().instruments;
  const auto has = [&](std::string_view uri) {
    return std::any_of(list.begin(), list.end(), [&](const core::InstrumentEntry& e) { return e.uri == uri; });
  };
  EXPECT_TRUE(has("sim:laser"));
  EXPECT_TRUE(has("sim:wasatch-785?sample=polystyrene"));
  EXPECT_EQ(ramanbench::instruments::classify_uri("sim:laser"), ramanbench::instruments::DeviceKind::laser);
  EXPECT_EQ(ramanbench::instruments::classify_uri("modbus-tcp://127.0.0.1:1502"),
            ramanbench::instruments::DeviceKind::laser);
  EXPECT_EQ(ramanbench::instruments::classify_uri("usb://2457:101e"),
            ramanbench::instruments::DeviceKind::spectrometer);
  EXPECT_EQ(ramanbench::instruments::classify_uri("sim:usb4000"), ramanbench::instruments::DeviceKind::spectrometer);
}

TEST(DeviceBench, BatchPlanIsValidatedAndRunByThePlanRunnerWithTheBenchsInstrumentsReleased) {
  const auto results = std::filesystem::temp_directory_path() / fmt::format("bench_batch_{}", ::getpid());
  std::filesystem::remove_all(results);
  Rig r(20, 1000ms, true, results);
  ASSERT_TRUE(r.connected());
  r.bench->submit(cmd::LoadPlan{"/nonexistent/plan.toml"});
  r.bench->submit(cmd::ValidatePlan{});
  ASSERT_TRUE(r.wait([&] { return r.status().batch.validated; }));
  EXPECT_FALSE(r.status().batch.valid);
  EXPECT_NE(r.status().batch.validation_message.find("/nonexistent/plan.toml"), std::string::npos)
      << r.status().batch.validation_message;
  r.bench->submit(cmd::RunPlan{});
  ASSERT_TRUE(r.wait([&] { return r.log_has("batch run refused: validate the plan first"); }));

  r.bench->submit(cmd::LoadPlan{(k_assets / "plans/polystyrene_repeats.toml").string()});
  r.bench->submit(cmd::ValidatePlan{});
  ASSERT_TRUE(r.wait([&] { return r.status().batch.valid; }));
  EXPECT_EQ(r.status().batch.total_steps, 5);
  r.bench->submit(cmd::RunPlan{});
  ASSERT_TRUE(r.wait([&] { return r.status().batch.running; }));
  ASSERT_TRUE(r.wait([&] { return !r.status().batch.running; }, 120000ms));
  const auto b = r.status().batch;
  EXPECT_TRUE(b.error.empty()) << b.error;
  EXPECT_EQ(b.done_steps, 5) << b.current_step;
  EXPECT_NE(b.current_step.find("done: 5 spectra"), std::string::npos) << b.current_step;
  EXPECT_EQ(r.laser().connection, core::Connection::disconnected) << "the runner owned the laser, not the bench";
  EXPECT_FALSE(device_emitting(*r.link));
  EXPECT_TRUE(std::filesystem::exists(results / "polystyrene_repeats" / "summary.csv"));
  r.bench->submit(cmd::OpenResults{b.results_dir});
  ASSERT_TRUE(r.wait([&] { return r.log_has("(5 spectra in summary.csv)"); }));
  std::filesystem::remove_all(results);
}
