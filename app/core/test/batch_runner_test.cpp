// The batch runner on simulated instruments: a full run (files, metadata, summary values
// against the sample's known bands), stop and resume (every spectrum exactly once), a
// journal of another plan, the power-at-sample hook with regulation to a target through a
// fake meter, and faults (interlock opening, spectrometer unplugged) that stop the run with
// the laser off, keep what was written and resume to completion.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ramanbench/core/batch/runner.hpp"
#include "ramanbench/instruments/modbus_client.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::batch;
using namespace std::chrono_literals;

namespace {

std::filesystem::path profiles() { return test::test_data_dir().parent_path().parent_path() / "assets" / "devices"; }

std::string plan_text(const std::string& laser, const std::string& spectrometer, int repeats,
                      const std::string& extra_sample = "") {
  return fmt::format(R"([plan]
name = "t"
[instruments]
laser = "{}"
spectrometer = "{}"
[acquisition]
integration_ms = 20
accumulations = 2
dark_frames = 2
throwaway_frames = 1
[[sample]]
name = "PS"
excitation_nm = [785]
power_mw = 60
repeats = {}
{}
[processing.baseline]
method = "arpls"
lam = 1e5
[processing.crop]
min = 300
max = 3200
[processing.peaks]
prominence_rel = 0.05
)",
                     laser, spectrometer, repeats, extra_sample);
}

Plan load(const std::string& text) {
  auto p = load_plan_text(text, "t.toml");
  EXPECT_TRUE(p) << p.error().message;
  return p ? *p : Plan{};
}

RunOptions options(const std::filesystem::path& out) {
  RunOptions o;
  o.out_dir = out;
  o.profile_dir = profiles();
  o.virtual_time = true;
  o.software_version = "test";
  return o;
}

// Every planned spectrum exactly once in summary.csv and on disk, each file readable.
void expect_complete(const std::filesystem::path& out, std::size_t planned) {
  auto rows = read_summary(out / "summary.csv");
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), planned);
  std::set<std::size_t> steps;
  for (const auto& r : *rows) {
    EXPECT_TRUE(steps.insert(r.step).second) << "step " << r.step << " twice";
    for (const char* ext : {".jdx", ".csv"}) {
      auto s = spectra::read_spectrum(out / (r.file + ext));
      EXPECT_TRUE(s) << r.file << ext << ": " << (s ? "" : s.error().message);
    }
    auto j = read_file(out / (r.file + ".json"));
    ASSERT_TRUE(j);
    EXPECT_FALSE(nlohmann::json::parse(*j, nullptr, false).is_discarded()) << r.file;
  }
  EXPECT_EQ(*steps.rbegin(), planned - 1);
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// The simulated laser as a real Modbus server, observed through its own connection.
struct TcpLaser {
  TcpLaser() : server(config()) {
    auto l = server.listen_tcp("127.0.0.1", 0);
    EXPECT_TRUE(l);
    server.start();
    uri = fmt::format("modbus-tcp://127.0.0.1:{}?unit=1&profile=ramanbench-laser", server.port());
  }
  ~TcpLaser() { server.stop(); }
  static instruments::LaserSimConfig config() {
    instruments::LaserSimConfig c;
    c.warmup = 0ms;
    return c;
  }
  instruments::ModbusSimServer server;
  std::string uri;
};

}  // namespace

TEST(BatchRunner, FullSimulatedRunWritesEverySpectrumWithItsMetadata) {
  test::TempDir dir;
  auto plan = load(
      plan_text("sim:laser?warmup_ms=0", "sim:usb2000plus?sample=polystyrene", 3,
                "[[sample]]\nname = \"PS-b\"\nexcitation_nm = 790\npower_mw = 30\nrepeats = 2\nintegration_ms = 10\n"));
  std::vector<Progress> seen;
  auto o = options(dir.path());
  o.on_progress = [&](const Progress& p) { seen.push_back(p); };
  auto rep = run_plan(plan, o);
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
  EXPECT_EQ(rep->planned, 5u);
  ASSERT_EQ(rep->spectra.size(), 5u);
  EXPECT_EQ(rep->laser_shutdown, "emission off (verified), disconnected");
  expect_complete(dir.path(), 5);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().done, 5u);
  EXPECT_EQ(seen.back().total, 5u);

  auto rows = read_summary(dir / "summary.csv");
  ASSERT_TRUE(rows);
  for (const auto& r : *rows) {
    const bool b = r.sample == "PS-b";
    EXPECT_DOUBLE_EQ(r.excitation_nm, b ? 790 : 785);
    EXPECT_DOUBLE_EQ(r.power_mw, b ? 30 : 60);
    EXPECT_DOUBLE_EQ(r.integration_ms, b ? 10 : 20);
    EXPECT_EQ(r.accumulations, 2);
    EXPECT_EQ(r.spectrometer, "USB2000+ USB2+F0001");
    ASSERT_TRUE(r.baseline_converged);
    // Polystyrene's strongest band in the sample model is the ring breathing mode at 1001 cm^-1
    // (uncorrected axis: within the simulator's calibration error).
    ASSERT_TRUE(r.peak_position && r.peak_snr);
    EXPECT_NEAR(*r.peak_position, 1001.4, 6) << r.file;
    EXPECT_GT(*r.peak_snr, 20) << r.file;
    // The strongest peak of summary.csv is the tallest row of that spectrum's peak table.
    auto peaks = read_file(dir / (r.file + ".peaks.csv"));
    ASSERT_TRUE(peaks);
    double tallest = 0;
    std::istringstream in(*peaks);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      tallest = std::max(tallest, std::stod(f.at(2)));
    }
    EXPECT_DOUBLE_EQ(tallest, *r.peak_height) << r.file;
  }
  // The JCAMP-DX file carries the acquisition's metadata.
  auto s = spectra::read_spectrum(dir / "PS-b_ex790.00nm_r002.jdx");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->meta.instrument_model, "USB2000+");
  EXPECT_EQ(s->meta.instrument_serial, "USB2+F0001");
  ASSERT_TRUE(s->meta.integration_time);
  EXPECT_NEAR(s->meta.integration_time->count(), 10, 1e-9);
  EXPECT_EQ(s->meta.accumulations, 2);
  ASSERT_TRUE(s->meta.excitation_nm && s->meta.laser_power_mw);
  EXPECT_NEAR(*s->meta.excitation_nm, 790, 0.05);
  EXPECT_NEAR(*s->meta.laser_power_mw, 30, 0.6);
  EXPECT_EQ(s->meta.timestamp_utc.size(), 24u) << s->meta.timestamp_utc;
  EXPECT_EQ(s->x_unit, spectra::XUnit::raman_shift_cm1);
  EXPECT_FALSE(s->meta.processing.empty());
  // The sidecar: processing, dark subtraction and the plan step.
  auto j = nlohmann::json::parse(*read_file(dir / "PS-b_ex790.00nm_r002.json"));
  EXPECT_EQ(j["processing"]["parameters"]["dark"], "stored spectrum");
  EXPECT_EQ(j["processing"]["baseline"]["converged"], true);
  const auto dumped = j.dump();
  EXPECT_NE(dumped.find("\"repeat\":\"2\""), std::string::npos) << dumped.substr(0, 2000);
  EXPECT_NE(dumped.find("sim:usb2000plus?sample=polystyrene"), std::string::npos);
}

TEST(BatchRunner, StopThenResumeTakesEverySpectrumExactlyOnce) {
  test::TempDir dir;
  auto plan = load(plan_text("sim:laser?warmup_ms=0", "sim:usb2000plus?sample=polystyrene", 8));
  std::stop_source stop;
  auto o = options(dir.path());
  o.stop = stop.get_token();
  o.on_progress = [&](const Progress& p) {
    if (p.done == 3) stop.request_stop();
  };
  auto first = run_plan(plan, o);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_EQ(first->outcome, RunOutcome::stopped);
  EXPECT_EQ(first->spectra.size(), 3u);
  // A second run into the same folder without --resume is refused.
  auto again = run_plan(plan, options(dir.path()));
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("--resume"), std::string::npos) << again.error().message;
  // Another plan cannot resume this run.
  auto other = load(plan_text("sim:laser?warmup_ms=0", "sim:usb2000plus?sample=polystyrene", 9));
  auto ro = options(dir.path());
  ro.resume = true;
  auto wrong = run_plan(other, ro);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("another plan"), std::string::npos) << wrong.error().message;
  // A torn journal tail (a kill mid-append) is ignored.
  {
    std::ofstream j(dir / "journal.jsonl", std::ios::app);
    j << R"({"type":"done","step":7,"sam)";
  }
  auto rest = run_plan(plan, ro);
  ASSERT_TRUE(rest) << rest.error().message;
  EXPECT_EQ(rest->outcome, RunOutcome::completed) << rest->reason;
  EXPECT_EQ(rest->resumed_done, 3u);
  EXPECT_EQ(rest->spectra.size(), 8u);
  expect_complete(dir.path(), 8);
}

TEST(BatchRunner, PowerAtSampleIsRecordedAndRegulatedToTheTarget) {
  TcpLaser laser;
  // A fake meter behind optics that pass 63 %: it reads the laser's monitor photodiode
  // (IR1, 0.1 mW) over its own Modbus connection, as a separate instrument would see it.
  instruments::ModbusTcpOptions mo;
  mo.port = laser.server.port();
  auto meter_link = instruments::make_modbus_tcp_client(mo);
  ASSERT_TRUE(meter_link->connect());
  constexpr double transmission = 0.63;
  int readings = 0;
  auto meter = [&]() -> Result<double> {
    ++readings;
    auto r = meter_link->read_input(1, 1);
    if (!r) return fail(Errc::device, "meter link");
    return transmission * 0.1 * (*r)[0];
  };
  test::TempDir dir;
  auto plan = load(plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 3, "target_power_at_sample_mw = 30\n"));
  auto o = options(dir.path());
  o.power_at_sample_mw = meter;
  auto rep = run_plan(plan, o);
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
  auto rows = read_summary(dir / "summary.csv");
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 3u);
  for (const auto& r : *rows) {
    ASSERT_TRUE(r.power_at_sample_mw);
    EXPECT_NEAR(*r.power_at_sample_mw, 30, 30 * 0.01 + 0.07) << r.file;  // tolerance + the 0.1 mW register step
    EXPECT_NEAR(r.power_mw, 30 / transmission, 0.03 * 30 / transmission) << r.file;  // 47.6 mW, not the plan's 60
  }
  EXPECT_GE(readings, 4);
  auto j = nlohmann::json::parse(*read_file(dir / (rows->front().file + ".json")));
  EXPECT_NE(j.dump().find("power_at_sample_mw"), std::string::npos);
  EXPECT_FALSE(laser.server.emission_enable());
}

TEST(BatchRunner, InterlockOpeningStopsTheRunLaserOffAndResumeCompletes) {
  TcpLaser laser;
  test::TempDir dir;
  auto plan = load(plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 6));
  auto o = options(dir.path());
  bool opened = false;
  o.on_progress = [&](const Progress& p) {
    if (p.done == 2 && !opened) {
      opened = true;
      laser.server.inject({instruments::SimFault::Kind::interlock_open});
    }
  };
  auto rep = run_plan(plan, o);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->outcome, RunOutcome::failed);
  EXPECT_NE(rep->reason.find("interlock"), std::string::npos) << rep->reason;
  EXPECT_EQ(rep->spectra.size(), 2u);
  EXPECT_FALSE(laser.server.emission_enable());
  EXPECT_NE(laser.server.state(), instruments::LaserState::emitting);
  auto rows = read_summary(dir / "summary.csv");
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 2u);
  // Interlock closed again: the run resumes and completes.
  laser.server.inject({instruments::SimFault::Kind::interlock_close});
  auto ro = options(dir.path());
  ro.resume = true;
  auto rest = run_plan(plan, ro);
  ASSERT_TRUE(rest) << rest.error().message;
  EXPECT_EQ(rest->outcome, RunOutcome::completed) << rest->reason;
  expect_complete(dir.path(), 6);
  EXPECT_FALSE(laser.server.emission_enable());
}

TEST(BatchRunner, SpectrometerUnpluggedStopsTheRunAndResumeCompletesWhenItIsBack) {
  TcpLaser laser;
  test::TempDir dir;
  // unplug_after counts acquisitions: 2 darks + 1 throwaway + 3 spectra, then gone.
  auto plan = load(plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene&unplug_after=6", 6));
  auto rep = run_plan(plan, options(dir.path()));
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->outcome, RunOutcome::failed);
  EXPECT_NE(rep->reason.find("spectrometer"), std::string::npos) << rep->reason;
  EXPECT_EQ(rep->spectra.size(), 3u);
  EXPECT_FALSE(laser.server.emission_enable());
  // Plugged back in (same plan, the URI without the fault: the instruments are not in the hash).
  auto back = load(plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 6));
  auto ro = options(dir.path());
  ro.resume = true;
  auto rest = run_plan(back, ro);
  ASSERT_TRUE(rest) << rest.error().message;
  EXPECT_EQ(rest->outcome, RunOutcome::completed) << rest->reason;
  expect_complete(dir.path(), 6);
}

TEST(BatchRunner, UnwritableOutputFolderFailsBeforeTheLaserEmits) {
  TcpLaser laser;
  test::TempDir dir;
  { std::ofstream f(dir / "file"); }
  auto plan = load(plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 2));
  auto rep = run_plan(plan, options(dir / "file" / "out"));
  ASSERT_FALSE(rep);
  EXPECT_NE(rep.error().message.find("cannot create the output folder"), std::string::npos) << rep.error().message;
  EXPECT_FALSE(laser.server.emission_enable());
}

// The simulated units a sweep plan names per excitation range (sim:...?range_nm=LO:HI).
TEST(BatchRunner, SimulatedSpectrometerSetUpForAnotherExcitation) {
  auto uv = instruments::open_spectrometer("sim:usb2000plus?sample=rb-film&range_nm=320:420", {});
  ASSERT_TRUE(uv) << uv.error().message;
  const auto wl = (*uv)->wavelengths_nm();
  ASSERT_EQ(wl.size(), 2048u);
  EXPECT_NEAR(wl.front(), 320, 1e-9);
  EXPECT_NEAR(wl.back(), 420, 1e-4);  // the EEPROM keeps the coefficients as text
  for (const char* bad :
       {"sim:usb2000plus?range_nm=420:320", "sim:usb2000plus?range_nm=abc", "sim:wasatch-785?range_nm=800:900"}) {
    auto b = instruments::open_spectrometer(bad, {});
    ASSERT_FALSE(b) << bad;
    EXPECT_NE(b.error().message.find("range_nm"), std::string::npos) << b.error().message;
  }
  auto u = instruments::open_spectrometer("sim:usb2000plus?unplug_after=x", {});
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("unplug_after"), std::string::npos) << u.error().message;
}

// Issue 9's batch: a simulated power meter named in the plan follows the laser through the
// runner's own coupling, and every spectrum's metadata carries the power at the sample.
TEST(BatchRunner, PlanPowerMeterRecordsThePowerAtTheSampleInEverySpectrum) {
  TcpLaser laser;
  test::TempDir dir;
  std::string text = plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 3);
  const std::string meter = "power_meter = \"sim:power-meter?coupling=0.4&offset_mw=0.2&noise_mw=0.05&seed=5\"\n";
  text.insert(text.find("spectrometer = "), meter);
  // The runner takes a spectrum once the laser is within power_tolerance_rel of its set-point,
  // and the simulated laser ramps, so the meter may read while the laser is still that close.
  const double tolerance_rel = 0.005;
  text.insert(text.find("integration_ms = 20"), fmt::format("power_tolerance_rel = {}\n", tolerance_rel));
  auto plan = load(text);
  ASSERT_EQ(plan.instruments.power_meter_uri, "sim:power-meter?coupling=0.4&offset_mw=0.2&noise_mw=0.05&seed=5");
  auto rep = run_plan(plan, options(dir.path()));
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
  auto rows = read_summary(dir / "summary.csv");
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 3u);
  for (const auto& r : *rows) {
    ASSERT_TRUE(r.power_at_sample_mw) << r.file;
    // 0.4 x the 60 mW emitted + 0.2 mW offset, within the settle tolerance, 3 sigma of the
    // meter's noise and half the laser's 0.1 mW register step, all seen through the coupling.
    EXPECT_NEAR(*r.power_at_sample_mw, 0.4 * 60 + 0.2, 0.4 * 60 * tolerance_rel + 3 * 0.05 + 0.4 * 0.05) << r.file;
    auto j = nlohmann::json::parse(*read_file(dir / (r.file + ".json")));
    const auto& extra = j.at("metadata").at("extra");
    ASSERT_TRUE(extra.contains("power_at_sample_mw")) << j.dump();
    EXPECT_NEAR(std::stod(extra.at("power_at_sample_mw").get<std::string>()), *r.power_at_sample_mw, 1e-9);
  }
  EXPECT_FALSE(laser.server.emission_enable());
}

TEST(BatchRunner, PlanPowerMeterRegulatesToATargetAtTheSample) {
  TcpLaser laser;
  test::TempDir dir;
  std::string text = plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 2, "target_power_at_sample_mw = 15\n");
  text.insert(text.find("spectrometer = "), "power_meter = \"sim:power-meter?coupling=0.5&noise_mw=0.02&seed=2\"\n");
  auto rep = run_plan(load(text), options(dir.path()));
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
  auto rows = read_summary(dir / "summary.csv");
  ASSERT_TRUE(rows);
  for (const auto& r : *rows) {
    ASSERT_TRUE(r.power_at_sample_mw);
    EXPECT_NEAR(*r.power_at_sample_mw, 15, 15 * 0.01 + 0.1) << r.file;
    EXPECT_NEAR(r.power_mw, 30, 1.0) << r.file;  // coupling 0.5: the set-point doubles the target
  }
}

TEST(BatchRunner, BadPowerMeterUriFailsBeforeAnythingMoves) {
  TcpLaser laser;
  test::TempDir dir;
  std::string text = plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 1);
  text.insert(text.find("spectrometer = "), "power_meter = \"sim:power-meter?coupling=7\"\n");
  auto rep = run_plan(load(text), options(dir.path()));
  ASSERT_FALSE(rep);
  EXPECT_NE(rep.error().message.find("power meter 'sim:power-meter?coupling=7'"), std::string::npos)
      << rep.error().message;
  EXPECT_FALSE(laser.server.emission_enable());
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.csv"));
}

#include "ramanbench/core/series/series_writer.hpp"

// Series mode from a plan: each step streams its exposures into one file, every frame kept,
// with the laser's wavelength and power in the file's metadata.
TEST(BatchRunner, SeriesModeStreamsEachStepIntoOneFile) {
  TcpLaser laser;
  test::TempDir dir;
  std::string text = plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 2,
                               "series_frames = 300\naccumulations = 1\nintegration_ms = 1\n");
  for (const char* fmt_name : {"h5", "csv"}) {
    std::string t = text;
    if (std::string(fmt_name) == "csv") t.insert(t.find("series_frames"), "series_format = \"csv\"\n");
    const auto out = dir.path() / fmt_name;
    auto rep = run_plan(load(t), options(out));
    ASSERT_TRUE(rep) << rep.error().message;
    ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
    auto rows = read_summary(out / "summary.csv");
    ASSERT_TRUE(rows);
    ASSERT_EQ(rows->size(), 2u);
    ASSERT_EQ(rep->spectra.size(), 2u);
    for (const auto& r : rep->spectra) {
      ASSERT_EQ(r.files.size(), 1u);
      EXPECT_EQ(r.files.front(), r.file + (std::string(fmt_name) == "csv" ? ".series.csv" : ".h5"));
      auto s = core::series::read_series(out / r.files.front());
      ASSERT_TRUE(s) << s.error().message;
      EXPECT_EQ(s->frames(), 300u) << r.file;
      for (std::size_t i = 0; i < s->seq.size(); ++i) ASSERT_EQ(s->seq[i], i) << "frame dropped in " << r.file;
      ASSERT_TRUE(s->meta.excitation_nm);
      EXPECT_NEAR(*s->meta.excitation_nm, 785, 0.05);
      ASSERT_TRUE(s->meta.power_mw);
      EXPECT_NEAR(*s->meta.power_mw, 60, 1.2);
      EXPECT_NEAR(s->meta.integration_ms, 1.0, 1e-9);
    }
  }
  EXPECT_FALSE(laser.server.emission_enable());
}

TEST(BatchRunner, SeriesModeNeedsSingleExposures) {
  auto p =
      load_plan_text(plan_text("sim:laser", "sim:usb2000plus", 1, "series_frames = 10\naccumulations = 4\n"), "s.toml");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("series_frames"), std::string::npos) << p.error().message;
  auto q = load_plan_text(
      plan_text("sim:laser", "sim:usb2000plus", 1, "series_frames = 10\nseries_format = \"xls\"\naccumulations = 1\n"),
      "s.toml");
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("s.toml:"), std::string::npos) << q.error().message;
  EXPECT_NE(q.error().message.find("series_format"), std::string::npos) << q.error().message;
}

// A series ends as soon as the laser stops emitting (here the interlock opens), keeping what
// it took; a 3000-frame series completes. (That a series longer than the laser's application
// lease keeps it renewed shows in real time, in AcquireProcess.KilledSeriesIsContinuedByResume:
// here virtual time makes the run short.)
TEST(BatchRunner, LongSeriesRenewsTheLeaseAndEndsWhenTheLaserStops) {
  TcpLaser laser;
  test::TempDir dir;
  const std::string text = plan_text(laser.uri, "sim:usb2000plus?sample=polystyrene", 1,
                                     "series_frames = 3000\naccumulations = 1\nintegration_ms = 1\n");
  auto rep = run_plan(load(text), options(dir.path() / "long"));  // 3 s of exposures in virtual time
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->outcome, RunOutcome::completed) << rep->reason;
  auto s = core::series::read_series(dir.path() / "long" / rep->spectra.front().files.front());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->frames(), 3000u);

  // The interlock opens once the series has a few blocks on disk.
  std::atomic<bool> done{false};
  std::thread opener([&] {
    while (!done) {
      std::error_code ec;
      for (const auto& e : std::filesystem::directory_iterator(dir.path() / "stopped", ec))
        if (e.path().extension() == ".h5" && std::filesystem::file_size(e.path(), ec) > 2'000'000) {
          instruments::SimFault open;
          open.kind = instruments::SimFault::Kind::interlock_open;
          laser.server.inject(open);
          return;
        }
      std::this_thread::sleep_for(2ms);
    }
  });
  auto stopped = run_plan(load(text), options(dir.path() / "stopped"));
  done = true;
  opener.join();
  ASSERT_TRUE(stopped) << stopped.error().message;
  EXPECT_EQ(stopped->outcome, RunOutcome::failed);
  EXPECT_NE(stopped->reason.find("laser stopped emitting"), std::string::npos) << stopped->reason;
  EXPECT_NE(stopped->reason.find("series stopped after"), std::string::npos) << stopped->reason;
  EXPECT_FALSE(laser.server.emission_enable());
  std::size_t kept = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "stopped"))
    if (e.path().extension() == ".h5") {
      auto k = core::series::read_series(e.path());
      ASSERT_TRUE(k) << k.error().message;
      kept = k->frames();
    }
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, 3000u);
}
