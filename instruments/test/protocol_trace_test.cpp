// The reference byte traces of tests/data/protocol (transcribed from Wasatch.PY, python-seabreeze
// and the Mini-Circuits notes by transcribe.py), replayed twice: against the driver over a replay
// transport (it must send exactly those bytes, in that order, and decode those replies), and
// against the simulator over its in-process transport (it must answer those bytes). Also the
// trace format itself: what a tracing transport writes reads back as the same transfers.
#include <gtest/gtest.h>

#include <fstream>

#include "spectrometer/ocean_spectrometer.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/instruments/power_meter_sim.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "ramanbench/instruments/usb_trace.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace std::chrono_literals;

namespace {

std::string trace_path(const std::string& name) { return (test::test_data_dir() / "protocol" / name).string(); }

std::shared_ptr<ReplayState> load(const std::string& name) {
  auto records = read_trace_file(trace_path(name));
  EXPECT_TRUE(records) << records.error().message;
  return std::make_shared<ReplayState>(records ? *records : std::vector<TraceRecord>{}, name);
}

void expect_whole_trace(const ReplayState& s) {
  EXPECT_FALSE(s.mismatch()) << *s.mismatch();
  EXPECT_EQ(s.consumed(), s.size()) << "the driver stopped before the trace's end";
}

UsbDeviceDescription usb_description(std::uint16_t vid, std::uint16_t pid, std::vector<std::uint8_t> endpoints) {
  UsbDeviceDescription d;
  d.vendor_id = vid;
  d.product_id = pid;
  d.speed_mbps = 480;
  for (auto ep : endpoints) d.endpoints.push_back({ep, 512});
  return d;
}

// Every record against the simulator: requests sent as recorded, replies and statuses compared.
void replay_against_sim(UsbTransport& t, const std::string& name) {
  auto records = read_trace_file(trace_path(name));
  ASSERT_TRUE(records) << records.error().message;
  for (const auto& r : *records) {
    const std::string at = name + ":" + std::to_string(r.line);
    std::vector<std::uint8_t> buf(std::max<std::size_t>(r.length, r.data.bytes.size()));
    UsbResult<std::size_t> got = usb_fail(UsbErrc::invalid, "not run");
    switch (r.kind) {
      case TraceKind::ctrl_out: got = t.control_out(r.setup, r.data.bytes, 1000ms); break;
      case TraceKind::ctrl_in: got = t.control_in(r.setup, buf, 1000ms); break;
      case TraceKind::bulk_out: got = t.bulk_out(r.endpoint, r.data.bytes, 1000ms); break;
      case TraceKind::bulk_in: got = t.bulk_in(r.endpoint, buf, r.status == "ok" ? 5000ms : 0ms); break;
      default: FAIL() << at << ": not a USB transfer";
    }
    if (r.status != "ok") {
      ASSERT_FALSE(got) << at << ": the simulator answered where the trace has " << r.status;
      EXPECT_EQ(to_string(got.error().code), r.status) << at;
      continue;
    }
    ASSERT_TRUE(got) << at << ": " << got.error().message;
    if (r.kind == TraceKind::ctrl_in || r.kind == TraceKind::bulk_in) {
      buf.resize(*got);
      EXPECT_TRUE(r.data.matches(buf)) << at
                                       << ": the simulator answered data=" << format_trace_bytes(TraceBytes::exact(buf))
                                       << ", the trace has data=" << format_trace_bytes(r.data);
    }
  }
}

}  // namespace

TEST(ProtocolTrace, FormatRoundTripsAndWildcardsMatchAnyByte) {
  TraceRecord r;
  r.kind = TraceKind::ctrl_out;
  r.setup = {0x40, 0xC7, 0x03E8, 0x0000};
  r.length = 8;
  r.data = TraceBytes::exact(std::vector<std::uint8_t>(8, 0));
  const auto line = format_trace_record(r);
  EXPECT_NE(line.find("ctrl_out 40 c7 03e8 0000 len=8 data=00*8 ok"), std::string::npos) << line;
  auto back = parse_trace(line + "\n", "x");
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 1u);
  EXPECT_EQ(format_trace_record((*back)[0]), line);
  auto frame = parse_trace_bytes("..*4+69");
  ASSERT_TRUE(frame);
  EXPECT_TRUE(frame->matches(std::vector<std::uint8_t>{1, 2, 3, 4, 0x69}));
  EXPECT_FALSE(frame->matches(std::vector<std::uint8_t>{1, 2, 3, 4, 0x68}));
  EXPECT_FALSE(frame->matches(std::vector<std::uint8_t>{1, 2, 3, 0x69}));
  auto bad = parse_trace("100.0 ctrl_out 40 c7 03e8 len=8 data=00*8 ok\n", "bad.trace");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.trace:1:"), std::string::npos) << bad.error().message;
}

TEST(ProtocolTrace, WasatchDriverSendsTheReferenceBytes) {
  auto state = load("wasatch_fx2_session.trace");
  auto s = open_wasatch_spectrometer(replay_opener(state, usb_description(0x24AA, 0x1000, {0x82, 0x86})));
  ASSERT_TRUE(s) << s.error().what() << (state->mismatch() ? "\n" + *state->mismatch() : "");
  EXPECT_EQ((*s)->identity().serial, "WP-00887");
  EXPECT_EQ((*s)->cooler_range_c()->second, 20);
  ASSERT_TRUE((*s)->set_integration(100ms));
  auto f = (*s)->acquire();
  ASSERT_TRUE(f) << f.error().what();
  auto* laser = (*s)->builtin_laser();
  ASSERT_TRUE(laser->set_power_mw(225));
  ASSERT_TRUE(laser->set_enabled(true));
  auto t = (*s)->detector_temperature_c();
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 66 - 0.016 * 0x0C73, 1e-4);
  ASSERT_TRUE(laser->set_enabled(false));
  expect_whole_trace(*state);
}

TEST(ProtocolTrace, WasatchSimulatorAnswersTheReferenceBytes) {
  SimScene scene;
  scene.sample = *find_sample("polystyrene");
  auto dev = std::make_shared<SimWasatchDevice>(sim_wasatch::make_unit(sim_wasatch::wasatch_785_fields()), scene,
                                                std::make_shared<ManualSimClock>());
  auto t = make_sim_transport(dev);
  replay_against_sim(*t, "wasatch_fx2_session.trace");
  EXPECT_TRUE(dev->laser_firing() == false);
}

TEST(ProtocolTrace, OceanDriversSendTheReferenceBytes) {
  for (auto [name, pid, serial, eps] : {std::tuple{"ocean_usb2000plus_session.trace", 0x101E, "USB2+F0001",
                                                   std::vector<std::uint8_t>{0x01, 0x81, 0x82}},
                                        std::tuple{"ocean_usb4000_session.trace", 0x1022, "USB4C0001",
                                                   std::vector<std::uint8_t>{0x01, 0x81, 0x82, 0x86}}}) {
    auto state = load(name);
    OceanOpenOptions o;
    o.init_wait = 0ms;
    o.drain_timeout = 0ms;
    auto s =
        open_ocean_spectrometer(replay_opener(state, usb_description(0x2457, static_cast<std::uint16_t>(pid), eps)), o);
    ASSERT_TRUE(s) << name << ": " << s.error().what() << (state->mismatch() ? "\n" + *state->mismatch() : "");
    EXPECT_EQ((*s)->identity().serial, serial);
    EXPECT_EQ((*s)->saturation_counts().value_or(0), 62000);
    ASSERT_TRUE((*s)->set_integration(10ms));
    auto f = (*s)->acquire();
    ASSERT_TRUE(f) << name << ": " << f.error().what();
    expect_whole_trace(*state);
  }
}

TEST(ProtocolTrace, OceanSimulatorsAnswerTheReferenceBytes) {
  for (auto [name, variant, serial] :
       {std::tuple{"ocean_usb2000plus_session.trace", &sim_ocean::usb2000plus(), "USB2+F0001"},
        std::tuple{"ocean_usb4000_session.trace", &sim_ocean::usb4000(), "USB4C0001"}}) {
    SimScene scene;
    scene.sample = *find_sample("polystyrene");
    scene.laser = [] { return LaserIllumination{true, 100, 785}; };
    auto dev = std::make_shared<SimOceanDevice>(sim_ocean::make_unit(*variant, serial), scene,
                                                std::make_shared<ManualSimClock>());
    auto t = make_sim_transport(dev);
    replay_against_sim(*t, name);
  }
}

TEST(ProtocolTrace, PwrSenDriverSendsTheReferenceBytes) {
  auto state = load("pwrsen_session.trace");
  HidDeviceInfo d;
  d.vendor_id = 0x20CE;
  d.product_id = 0x0011;
  d.manufacturer = "Mini-Circuits";
  PwrSenOptions o;
  o.uri = "hid://20ce:0011";
  o.clock = std::make_shared<ManualClock>();
  auto m = open_pwrsen_power_meter(replay_hid_opener(state, d), o);
  ASSERT_TRUE(m) << m.error().what() << (state->mismatch() ? "\n" + *state->mismatch() : "");
  EXPECT_EQ((*m)->identity().model, "PWR-SEN-6GHS+");
  auto r = (*m)->read_power();
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_DOUBLE_EQ(r->power_dbm, -12.25);
  expect_whole_trace(*state);
}

TEST(ProtocolTrace, PwrSenSimulatorAnswersTheReferenceBytes) {
  // 10^(-12.25 / 10) mW at the sensor: the simulated bench's 100 mW through this coupling.
  SimPowerMeterOptions o;
  o.coupling = std::pow(10.0, -1.225) / 100.0;
  auto clock = std::make_shared<ManualClock>();
  auto sensor = std::make_shared<SimPowerSensor>(
      o,
      [] {
        return LaserIllumination{true, 100, 785};
      },
      sim_clock_over(clock));
  auto t = make_sim_hid_transport(sensor);
  auto records = read_trace_file(trace_path("pwrsen_session.trace"));
  ASSERT_TRUE(records) << records.error().message;
  for (const auto& r : *records) {
    const std::string at = "pwrsen_session.trace:" + std::to_string(r.line);
    if (r.kind == TraceKind::hid_write) {
      ASSERT_TRUE(t->write(r.data.bytes)) << at;
      continue;
    }
    std::vector<std::uint8_t> buf(r.length);
    auto got = t->read(buf, r.status == "ok" ? HidTimeout(1000) : HidTimeout(0));
    if (r.status != "ok") {
      EXPECT_FALSE(got) << at << ": the sensor answered where the trace has " << r.status;
      continue;
    }
    ASSERT_TRUE(got) << at << ": " << got.error().message;
    buf.resize(*got);
    EXPECT_TRUE(r.data.matches(buf)) << at
                                     << ": the sensor answered data=" << format_trace_bytes(TraceBytes::exact(buf));
  }
}

TEST(ProtocolTrace, WhatATracingTransportWritesReplaysAgainstTheDriver) {
  // Capture a session with the simulator behind a tracing transport, then replay the file
  // against a fresh driver: the same requests, and the simulator's replies decode the same.
  test::TempDir dir;
  const auto path = (dir / "capture.trace").string();
  {
    auto sink = TraceSink::open_file(path);
    ASSERT_TRUE(sink) << sink.error().message;
    SimScene scene;
    scene.sample = *find_sample("polystyrene");
    scene.laser = [] { return LaserIllumination{true, 100, 785}; };
    auto dev = std::make_shared<SimOceanDevice>(sim_ocean::make_unit(sim_ocean::usb2000plus(), "TRACE0001"), scene,
                                                std::make_shared<ManualSimClock>());
    OceanOpenOptions o;
    o.init_wait = 0ms;
    o.drain_timeout = 0ms;
    auto s = open_ocean_spectrometer(tracing_opener(sim_opener(dev), *sink), o);
    ASSERT_TRUE(s) << s.error().what();
    ASSERT_TRUE((*s)->acquire());
  }
  auto records = read_trace_file(path);
  ASSERT_TRUE(records) << records.error().message;
  EXPECT_GT(records->size(), 20u);
  auto state = std::make_shared<ReplayState>(*records, "capture.trace");
  OceanOpenOptions o;
  o.init_wait = 0ms;
  o.drain_timeout = 0ms;
  auto s = open_ocean_spectrometer(replay_opener(state, usb_description(0x2457, 0x101E, {0x01, 0x81, 0x82})), o);
  ASSERT_TRUE(s) << s.error().what();
  EXPECT_EQ((*s)->identity().serial, "TRACE0001");
  ASSERT_TRUE((*s)->acquire());
  expect_whole_trace(*state);
}
