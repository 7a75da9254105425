// Process-level laser tests: `ramanbench sim laser` is a real Modbus server that
// `ramanbench laser` and mbpoll both control; a SIGKILLed emitting client is caught by the
// device watchdog; SIGTERM/--for end emission; run-time faults on the simulator's stdin; the
// project's driver against a third-party (pymodbus) server with the same map.
#include <gtest/gtest.h>

#include "ramanbench/test_support.hpp"
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <thread>

#include "laser_process.hpp"
#include "ramanbench/instruments/laser_factory.hpp"
#include "ramanbench/instruments/modbus_client.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace ramanbench::test;
using namespace std::chrono_literals;

namespace {

struct Sim {
  explicit Sim(std::vector<std::string> extra = {}, const std::string& listen = "127.0.0.1:0") {
    std::vector<std::string> argv = {RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", listen};
    argv.insert(argv.end(), extra.begin(), extra.end());
    proc = std::make_unique<ChildProcess>(argv);
    auto line = proc->wait_for("listening on", 10s);
    EXPECT_TRUE(line) << proc->output();
    if (!line) return;
    std::smatch m;
    // The address actually bound: "127.0.0.1", "[::1]", never the name given.
    std::regex re("modbus-tcp://(\\[[0-9a-f:]+\\]|[0-9.]+):([0-9]+)\\?");
    if (std::regex_search(*line, m, re)) {
      host = m[1];
      port = std::stoi(m[2]);
    }
    EXPECT_GT(port, 0) << *line;
    uri = "modbus-tcp://" + host + ":" + std::to_string(port) + "?unit=1&profile=ramanbench-laser";
  }
  // IR0 (STATE) and IR7 (FAULTS) read by a separate plain client, which never writes.
  std::pair<int, int> state_and_faults() {
    ModbusTcpOptions o;
    o.host = host;
    o.port = static_cast<unsigned>(port);
    auto c = make_modbus_tcp_client(o);
    if (!c->connect()) return {-1, -1};
    auto r = c->read_input(0, 8);
    if (!r) return {-1, -1};
    return {(*r)[0], (*r)[7]};
  }
  bool wait_state(int state, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (state_and_faults().first == state) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::unique_ptr<ChildProcess> proc;
  std::string host;
  int port = 0;
  std::string uri;
};

constexpr int k_armed = 1;
constexpr int k_emitting = 3;
constexpr int k_fault = 4;

RunResult laser(const std::string& uri, std::vector<std::string> args) {
  std::vector<std::string> argv = {RAMANBENCH_BIN, "laser", "--uri", uri};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv);
}

std::vector<std::string> mbpoll(int port, std::vector<std::string> args) {
  std::vector<std::string> argv = {MBPOLL_BIN, "-m", "tcp", "-p", std::to_string(port), "-0", "-1", "-o", "1"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

}  // namespace

TEST(LaserProcess, CliAndMbpollBothControlTheSimulator) {
  if (std::string(MBPOLL_BIN).empty()) RAMANBENCH_MISSING("mbpoll (Debian package mbpoll)");
  Sim sim({"--warmup-ms", "0"});
  ASSERT_GT(sim.port, 0);
  auto s = laser(sim.uri, {"status", "--json"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("\"state\":\"ARMED\""), std::string::npos) << s.output;
  auto p = laser(sim.uri, {"set-power", "50"});
  ASSERT_EQ(p.exit_code, 0) << p.output;
  // mbpoll reads the set-point the CLI wrote (HR0 = 500 x 0.1 mW) ...
  auto r = run_command(mbpoll(sim.port, {"-t", "4", "-r", "0", "-c", "1", "127.0.0.1"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("[0]: \t500"), std::string::npos) << r.output;
  // ... and switches emission on (coil 0), which the CLI then sees.
  r = run_command(mbpoll(sim.port, {"-t", "0", "-r", "0", "127.0.0.1", "1"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  s = laser(sim.uri, {"status", "--json"});
  EXPECT_TRUE(s.output.find("\"state\":\"WARMUP\"") != std::string::npos ||
              s.output.find("\"state\":\"EMITTING\"") != std::string::npos)
      << s.output;
  auto off = laser(sim.uri, {"off"});
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_EQ(sim.state_and_faults().first, k_armed);
  // Out of range through mbpoll: Modbus exception 03, and the set-point is unchanged.
  r = run_command(mbpoll(sim.port, {"-t", "4", "-r", "0", "127.0.0.1", "9999"}));
  EXPECT_NE(r.exit_code, 0) << r.output;
  r = run_command(mbpoll(sim.port, {"-t", "3", "-r", "0", "-c", "8", "127.0.0.1"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("[9]"), std::string::npos) << r.output;       // only 8 asked for: no IR9
  EXPECT_NE(r.output.find("[0]: \t1"), std::string::npos) << r.output;  // ARMED
  sim.proc->signal(SIGTERM);
  EXPECT_EQ(sim.proc->wait(5s), 0);
}

TEST(LaserProcess, CommandLineFaultsFire) {
  Sim sim({"--fault", "overtemp@100", "--fault", "late=5"});
  EXPECT_TRUE(sim.wait_state(k_fault, 3s));
  EXPECT_EQ(sim.state_and_faults().second, 4);  // DIODE_OVERTEMP
  auto bad = run_command({RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", "127.0.0.1:0", "--fault", "bogus"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("unknown fault"), std::string::npos) << bad.output;
  auto remote = run_command({RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", "0.0.0.0:0"});
  EXPECT_EQ(remote.exit_code, 1);
  EXPECT_NE(remote.output.find("loopback"), std::string::npos) << remote.output;
  EXPECT_EQ(run_command({RAMANBENCH_BIN, "sim", "laser"}).exit_code, 2);
}

TEST(LaserProcess, BadInputIsOneLineAndTheLaserStaysOff) {
  Sim sim;
  auto p = laser(sim.uri, {"set-power", "600"});
  EXPECT_EQ(p.exit_code, 1);
  EXPECT_NE(p.output.find("0 ... 500 mW"), std::string::npos) << p.output;
  auto w = laser(sim.uri, {"set-wavelength", "900"});
  EXPECT_EQ(w.exit_code, 1);
  EXPECT_NE(w.output.find("770 ... 800 nm"), std::string::npos) << w.output;
  auto u = laser("modbus-tcp://127.0.0.1:" + std::to_string(sim.port) + "?profile=nope", {"status"});
  EXPECT_EQ(u.exit_code, 1);
  EXPECT_NE(u.output.find("nope"), std::string::npos);
  auto usage = laser(sim.uri, {"frobnicate"});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_EQ(sim.state_and_faults().first, k_armed);
}

TEST(LaserProcess, SigkilledClientIsCaughtByTheDeviceWatchdog) {
  Sim sim({"--watchdog-ms", "500", "--warmup-ms", "0"});
  ChildProcess on({RAMANBENCH_BIN, "laser", "--uri", sim.uri, "on", "--power", "50"});
  ASSERT_TRUE(on.wait_for("emission requested", 10s)) << on.output();
  ASSERT_TRUE(sim.wait_state(k_emitting, 3s));
  std::this_thread::sleep_for(700ms);  // longer than the watchdog: the beats keep it emitting
  EXPECT_EQ(sim.state_and_faults().first, k_emitting);
  on.signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  EXPECT_EQ(on.wait(2s), 128 + SIGKILL);
  ASSERT_TRUE(sim.wait_state(k_fault, 2s));
  const auto after = std::chrono::steady_clock::now() - killed;
  const auto after_ms = std::chrono::duration_cast<std::chrono::milliseconds>(after).count();
  RecordProperty("watchdog_off_after_kill_ms", static_cast<int>(after_ms));
  std::printf("emission off %lld ms after SIGKILL (watchdog 500 ms)\n", static_cast<long long>(after_ms));
  // Within the watchdog time (500 ms) plus the beat period and a control cycle.
  EXPECT_LT(after, 500ms + 200ms) << std::chrono::duration_cast<std::chrono::milliseconds>(after).count() << " ms";
  EXPECT_EQ(sim.state_and_faults().second, 2);  // FAULTS = WATCHDOG
}

TEST(LaserProcess, SigtermAndSigintAndForEndEmission) {
  Sim sim({"--warmup-ms", "0"});
  for (int sig : {SIGTERM, SIGINT}) {
    ChildProcess on({RAMANBENCH_BIN, "laser", "--uri", sim.uri, "on", "--power", "20"});
    ASSERT_TRUE(on.wait_for("emission requested", 10s)) << on.output();
    ASSERT_TRUE(sim.wait_state(k_emitting, 3s));
    on.signal(sig);
    EXPECT_EQ(on.wait(3s), 0) << on.output();
    EXPECT_NE(on.output().find("emission off"), std::string::npos);
    EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));
  }
  auto r = laser(sim.uri, {"on", "--power", "20", "--for", "0.8"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("state EMITTING"), std::string::npos) << r.output;
  EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));
}

TEST(LaserProcess, RunTimeFaultOnTheSimulatorsStdinStopsTheClient) {
  Sim sim({"--warmup-ms", "0"});
  ChildProcess on({RAMANBENCH_BIN, "laser", "--uri", sim.uri, "on", "--power", "20"});
  ASSERT_TRUE(on.wait_for("emission requested", 10s)) << on.output();
  sim.proc->write_stdin("interlock-open\n");
  EXPECT_EQ(on.wait(3s), 1) << on.output();
  EXPECT_NE(on.output().find("interlock"), std::string::npos) << on.output();
  EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_fault, 1));  // FAULT + INTERLOCK
  sim.proc->write_stdin("interlock-close\n");
  std::this_thread::sleep_for(50ms);
  auto a = laser(sim.uri, {"arm"});
  EXPECT_EQ(a.exit_code, 0) << a.output;
  EXPECT_TRUE(sim.wait_state(k_armed, 1s));
}

// Row "Server process dies" with a real process: the client gets a clear link-lost error fast.
TEST(LaserProcess, SimulatorExitsAndTheClientSeesTheLinkGo) {
  Sim sim({"--warmup-ms", "0"});
  ChildProcess on({RAMANBENCH_BIN, "laser", "--uri", sim.uri, "on", "--power", "20"});
  ASSERT_TRUE(on.wait_for("emission requested", 10s)) << on.output();
  sim.proc->write_stdin("exit\n");
  EXPECT_EQ(sim.proc->wait(3s), 3);
  EXPECT_EQ(on.wait(3s), 1) << on.output();
  EXPECT_NE(on.output().find("link lost"), std::string::npos) << on.output();
}

TEST(LaserProcess, SimulatorOverRtuPty) {
  const auto dir = std::filesystem::temp_directory_path() / ("rb-laser-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string link = (dir / "ttyRBL").string();
  ChildProcess sim({RAMANBENCH_BIN, "sim", "laser", "--modbus-rtu", link});
  ASSERT_TRUE(sim.wait_for("listening on", 10s)) << sim.output();
  auto s = laser("modbus-rtu://" + link + "?baud=115200&unit=1", {"status", "--json"});
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("\"state\":\"ARMED\""), std::string::npos) << s.output;
  if (!std::string(MBPOLL_BIN).empty()) {
    auto r = run_command(
        {MBPOLL_BIN, "-m", "rtu", "-b", "115200", "-P", "none", "-0", "-1", "-o", "1", "-t", "3", "-r", "9", link});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("[9]: \t1"), std::string::npos) << r.output;  // MAP_VERSION over RTU
  }
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(5s), 0);
  std::filesystem::remove_all(dir);
}

// The project's driver against a third-party server (pymodbus) with the same map.
TEST(LaserProcess, DriverAgainstPymodbusServer) {
  if (std::string(PYTHON3_BIN).empty() || run_command({PYTHON3_BIN, "-c", "import pymodbus"}).exit_code != 0)
    RAMANBENCH_MISSING("a working pymodbus in " << PYTHON3_BIN
                                                << " (python3-pymodbus python3-serial python3-serial-asyncio)");
  ChildProcess py({PYTHON3_BIN, PYMODBUS_SERVER});
  auto line = py.wait_for("port ", 10s);
  ASSERT_TRUE(line) << py.output();
  const std::string uri = "modbus-tcp://127.0.0.1:" + line->substr(line->find(' ') + 1) + "?profile=ramanbench-laser";
  auto l = open_laser(uri, {});
  ASSERT_TRUE(l);
  auto c = (*l)->connect();
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_EQ((*l)->identity().map_version, 1);
  EXPECT_DOUBLE_EQ((*l)->identity().tune_max_nm, 800.0);
  ASSERT_TRUE((*l)->set_power_mw(42.0));
  ASSERT_TRUE((*l)->set_wavelength_nm(790.0));
  auto e = (*l)->enable_emission();
  ASSERT_TRUE(e) << e.error().what();
  auto st = (*l)->status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, LaserState::emitting);
  EXPECT_DOUBLE_EQ(*st->actual_power_mw, 42.0);
  ASSERT_TRUE((*l)->heartbeat());
  (*l)->disconnect();  // emission off
  ModbusTcpOptions o;
  o.port = static_cast<unsigned>(std::stoi(line->substr(line->find(' ') + 1)));
  auto raw = make_modbus_tcp_client(o);
  ASSERT_TRUE(raw->connect());
  auto coil = raw->read_coils(0, 1);
  ASSERT_TRUE(coil);
  EXPECT_FALSE((*coil)[0]);
  py.signal(SIGTERM);
  EXPECT_TRUE(py.wait(5s));
}

// Issue 16: "emission off" only after a status read shows it. A device that is stopped
// (SIGSTOP), hangs (--fault hang) or dies gets "laser state UNKNOWN ... check the laser" and exit
// 1, never a claim that emission is off.
TEST(LaserProcess, NoEmissionOffClaimWhenTheDeviceStopsAnswering) {
  for (const std::string how : {"sigstop", "hang", "killed"}) {
    Sim sim({"--warmup-ms", "0"});
    ChildProcess on({RAMANBENCH_BIN, "laser", "--uri", sim.uri, "on", "--power", "50", "--for", "8"});
    ASSERT_TRUE(on.wait_for("emission requested", 10s)) << on.output();
    ASSERT_TRUE(sim.wait_state(k_emitting, 3s)) << how;
    if (how == "sigstop") sim.proc->signal(SIGSTOP);
    if (how == "hang") sim.proc->write_stdin("hang\n");
    if (how == "killed") sim.proc->signal(SIGKILL);
    const auto rc = on.wait(20s);
    if (how == "sigstop") sim.proc->signal(SIGCONT);
    EXPECT_EQ(rc, 1) << how << ": " << on.output();
    EXPECT_EQ(on.output().find("emission off"), std::string::npos) << how << ": " << on.output();
    EXPECT_NE(on.output().find("laser state UNKNOWN: the device stopped answering"), std::string::npos)
        << how << ": " << on.output();
    EXPECT_NE(on.output().find("check the laser"), std::string::npos) << how;
  }
}

TEST(LaserProcess, EmissionOffIsPrintedWithTheStateTheLaserReports) {
  Sim sim({"--warmup-ms", "0"});
  auto r = laser(sim.uri, {"on", "--power", "20", "--for", "0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("emission off (laser reports ARMED)"), std::string::npos) << r.output;
}

// Host names on both sides go through getaddrinfo: the simulator binds what the name resolves
// to and prints that address; the driver connects to a name; loopback is 127.0.0.0/8 and ::1,
// both allowed without --allow-remote; anything else needs it.
TEST(LaserProcess, HostNamesResolveOnBothSides) {
  if (std::string(MBPOLL_BIN).empty()) RAMANBENCH_MISSING("mbpoll (Debian package mbpoll)");
  Sim by_name({"--warmup-ms", "0"}, "localhost:0");
  ASSERT_GT(by_name.port, 0) << by_name.proc->output();
  EXPECT_EQ(by_name.proc->output().find("localhost"), std::string::npos) << by_name.proc->output();
  EXPECT_TRUE(by_name.host.starts_with("127.") || by_name.host == "[::1]") << by_name.host;
  auto s =
      laser("modbus-tcp://localhost:" + std::to_string(by_name.port) + "?unit=1&profile=ramanbench-laser", {"status"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("state ARMED"), std::string::npos) << s.output;

  Sim v6({"--warmup-ms", "0"}, "[::1]:0");
  ASSERT_EQ(v6.host, "[::1]") << v6.proc->output();
  s = laser(v6.uri, {"status"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("state ARMED"), std::string::npos) << s.output;
  // A third-party client over IPv6 reads the same simulator (IR0 STATE = 1, ARMED).
  auto r = run_command(mbpoll(v6.port, {"-t", "3", "-r", "0", "-c", "1", "::1"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("[0]: \t1"), std::string::npos) << r.output;

  Sim other_loopback({}, "127.0.0.2:0");
  EXPECT_EQ(other_loopback.host, "127.0.0.2") << other_loopback.proc->output();
  s = laser(other_loopback.uri, {"status"});
  EXPECT_EQ(s.exit_code, 0) << s.output;

  for (const std::string bad : {"10.0.0.1:0", ":0", "0.0.0.0:0"}) {
    auto b = run_command({RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", bad});
    EXPECT_EQ(b.exit_code, 1) << bad << ": " << b.output;
    EXPECT_NE(b.output.find("is not a loopback address (127.0.0.0/8, ::1)"), std::string::npos) << b.output;
    EXPECT_NE(b.output.find("--allow-remote"), std::string::npos) << b.output;
  }
  auto unknown = run_command({RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", "no-such-host.invalid:0"});
  EXPECT_EQ(unknown.exit_code, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("host 'no-such-host.invalid'"), std::string::npos) << unknown.output;
  auto client = laser("modbus-tcp://no-such-host.invalid:" + std::to_string(v6.port), {"status"});
  EXPECT_EQ(client.exit_code, 1) << client.output;
  EXPECT_NE(client.output.find("host 'no-such-host.invalid'"), std::string::npos) << client.output;
  EXPECT_EQ(client.output.find("unreachable"), std::string::npos) << client.output;
}
