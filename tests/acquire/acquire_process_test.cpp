// `ramanbench acquire` as a process: SIGKILL at random moments then --resume gives every
// planned spectrum exactly once with no corrupt or temporary file; SIGINT/SIGTERM, an
// interlock opening, a full disk and an uncreatable output folder each end the run with the
// laser off (read from the simulator over its own Modbus connection), a one-line reason and
// exit code 1, keep what was written, and --resume completes the run once the cause is gone.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <thread>

#include "laser_process.hpp"
#include "ramanbench/core/batch/summary.hpp"
#include "ramanbench/core/series/series_writer.hpp"
#include "ramanbench/instruments/modbus_client.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr int k_armed = 1;
constexpr int k_emitting = 3;
constexpr int k_fault = 4;

struct SimLaser {
  SimLaser() {
    proc = std::make_unique<ChildProcess>(
        std::vector<std::string>{RAMANBENCH_BIN, "sim", "laser", "--modbus-tcp", "127.0.0.1:0", "--warmup-ms", "0"});
    auto line = proc->wait_for("listening on", 20s);
    EXPECT_TRUE(line) << proc->output();
    if (!line) return;
    std::smatch m;
    if (std::regex_search(*line, m, std::regex("127\\.0\\.0\\.1:([0-9]+)"))) port = std::stoi(m[1]);
    uri = fmt::format("modbus-tcp://127.0.0.1:{}?unit=1&profile=ramanbench-laser", port);
  }
  ~SimLaser() {
    proc->signal(SIGTERM);
    (void)proc->wait(5s);
  }
  // IR0 STATE and IR7 FAULTS through a separate connection that never writes.
  std::pair<int, int> state_and_faults() const {
    instruments::ModbusTcpOptions o;
    o.port = static_cast<unsigned>(port);
    auto c = instruments::make_modbus_tcp_client(o);
    if (!c->connect()) return {-1, -1};
    auto r = c->read_input(0, 8);
    if (!r) return {-1, -1};
    return {(*r)[0], (*r)[7]};
  }
  bool wait_state(int state, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (state_and_faults().first == state) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  std::unique_ptr<ChildProcess> proc;
  int port = 0;
  std::string uri;
};

std::string plan_text(const std::string& laser, int repeats, int integration_ms, const std::string& name = "t") {
  return fmt::format(R"([plan]
name = "{}"
[instruments]
laser = "{}"
spectrometer = "sim:usb2000plus?sample=polystyrene"
[acquisition]
integration_ms = {}
dark_frames = 2
[[sample]]
name = "PS"
excitation_nm = [785]
power_mw = 50
repeats = {}
[processing.baseline]
method = "arpls"
[output]
formats = ["csv", "jdx", "json"]
)",
                     name, laser, integration_ms, repeats);
}

fs::path write_plan(const TempDir& dir, const std::string& text) {
  const auto p = dir / "plan.toml";
  std::ofstream(p) << text;
  return p;
}

std::vector<std::string> acquire(const fs::path& plan, const fs::path& out, bool resume) {
  std::vector<std::string> a = {RAMANBENCH_BIN, "acquire", "--plan", plan.string(), "--out", out.string()};
  if (resume) a.push_back("--resume");
  return a;
}

// Every planned spectrum exactly once in summary.csv and on disk, each file readable, no
// temporary file left; returns the number of rows.
std::size_t check_outputs(const fs::path& out, std::size_t planned_or_zero) {
  auto rows = core::batch::read_summary(out / "summary.csv");
  EXPECT_TRUE(rows) << rows.error().message;
  if (!rows) return 0;
  std::set<std::size_t> steps;
  for (const auto& r : *rows) {
    EXPECT_TRUE(steps.insert(r.step).second) << "step " << r.step << " twice";
    for (const char* ext : {".csv", ".jdx"}) {
      auto s = spectra::read_spectrum(out / (r.file + ext));
      EXPECT_TRUE(s) << r.file << ext << ": " << (s ? "" : s.error().message);
    }
    auto j = read_file(out / (r.file + ".json"));
    EXPECT_TRUE(j && j->size() > 10 && j->back() == '\n') << r.file;
  }
  if (planned_or_zero > 0) {
    EXPECT_EQ(rows->size(), planned_or_zero);
    EXPECT_EQ(steps.size(), planned_or_zero);
    if (!steps.empty()) {
      EXPECT_EQ(*steps.rbegin(), planned_or_zero - 1);
    }
    std::size_t jdx = 0;
    for (const auto& e : fs::directory_iterator(out)) {
      const auto name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
      if (e.path().extension() == ".jdx") ++jdx;
    }
    EXPECT_EQ(jdx, planned_or_zero);
  }
  return rows->size();
}

}  // namespace

TEST(AcquireProcess, KillNineAtRandomMomentsThenResumeGivesEverySpectrumOnce) {
  constexpr int repeats = 30;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    TempDir dir;
    const auto plan = write_plan(dir, plan_text("sim:laser?warmup_ms=0", repeats, 5));
    const auto out = dir / "out";
    std::mt19937 rng(seed);
    int kills = 0;
    for (int attempt = 0; attempt < 12; ++attempt) {
      const bool resume = fs::exists(out / "journal.jsonl");
      const auto rows = core::batch::read_summary(out / "summary.csv");
      const int done = rows ? static_cast<int>(rows->size()) : 0;
      ChildProcess p(acquire(plan, out, resume));
      if (kills < 3 && done < repeats - 3) {
        // A random moment of the run, whatever the machine's speed: after a random number of
        // spectra (0: during start-up and darks), plus up to 25 ms into the next one.
        const int after = std::uniform_int_distribution<int>(done, repeats - 2)(rng);
        if (after > done) {
          ASSERT_TRUE(p.wait_for(fmt::format("[{}/{}]", after, repeats), 120s)) << p.output();
        }
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 25000)(rng)));
        p.signal(SIGKILL);
        const auto rc = p.wait(20s);
        ASSERT_TRUE(rc);
        if (*rc == 128 + SIGKILL) {
          ++kills;
          continue;
        }
        ASSERT_EQ(*rc, 0) << p.output();  // it finished before the kill
        break;
      }
      const auto rc = p.wait(120s);
      ASSERT_TRUE(rc) << p.output();
      ASSERT_EQ(*rc, 0) << p.output();
      EXPECT_NE(p.output().find("completed: 30 spectra"), std::string::npos) << p.output();
      break;
    }
    RecordProperty(fmt::format("kills_seed_{}", seed), kills);
    EXPECT_GE(kills, 1) << "seed " << seed;
    check_outputs(out, repeats);
  }
}

TEST(AcquireProcess, SigintAndSigtermStopTheRunWithTheLaserOffAndResumeContinues) {
  SimLaser sim;
  ASSERT_GT(sim.port, 0);
  TempDir dir;
  const auto plan = write_plan(dir, plan_text(sim.uri, 400, 20));
  const auto out = dir / "out";
  bool resume = false;
  for (int sig : {SIGINT, SIGTERM}) {
    ChildProcess p(acquire(plan, out, resume));
    ASSERT_TRUE(p.wait_for("written", 60s)) << p.output();
    ASSERT_TRUE(sim.wait_state(k_emitting, 10s));
    p.signal(sig);
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc);
    EXPECT_EQ(*rc, 1) << p.output();
    EXPECT_NE(p.output().find("stopped by request"), std::string::npos) << p.output();
    EXPECT_NE(p.output().find("--resume"), std::string::npos) << p.output();
    EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));  // emission off, no watchdog fault
    EXPECT_GT(check_outputs(out, 0), 0u);
    resume = true;
  }
}

TEST(AcquireProcess, InterlockOpeningStopsTheRunAndResumeCompletesWhenItCloses) {
  SimLaser sim;
  ASSERT_GT(sim.port, 0);
  TempDir dir;
  constexpr int repeats = 12;
  const auto plan = write_plan(dir, plan_text(sim.uri, repeats, 30));
  const auto out = dir / "out";
  {
    ChildProcess p(acquire(plan, out, false));
    ASSERT_TRUE(p.wait_for("[3/12]", 60s)) << p.output();
    sim.proc->write_stdin("interlock-open\n");
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc);
    EXPECT_EQ(*rc, 1) << p.output();
    EXPECT_NE(p.output().find("interlock"), std::string::npos) << p.output();
    const auto [state, faults] = sim.state_and_faults();
    EXPECT_NE(state, k_emitting);
    EXPECT_EQ(state, k_fault);
    EXPECT_EQ(faults & 1, 1);  // INTERLOCK latched
    const auto written = check_outputs(out, 0);
    EXPECT_GE(written, 3u);
    EXPECT_LT(written, static_cast<std::size_t>(repeats));
  }
  sim.proc->write_stdin("interlock-close\n");
  auto r = run_command(acquire(plan, out, true), 120s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  check_outputs(out, repeats);
  EXPECT_EQ(sim.state_and_faults().first, k_armed);
}

TEST(AcquireProcess, DiskFullStopsTheRunKeepsWhatWasWrittenAndResumeCompletes) {
  TempDir dir;
  const auto mnt = dir / "small";
  fs::create_directories(mnt);
  // A 400 kB filesystem: room for a few spectra (each ~100 kB of CSV, JCAMP-DX and JSON).
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=400k") != 0)
    RAMANBENCH_MISSING("a tmpfs mount for the disk-full test (" << std::strerror(errno) << ")");
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  SimLaser sim;
  ASSERT_GT(sim.port, 0);
  constexpr int repeats = 10;
  const auto plan = write_plan(dir, plan_text(sim.uri, repeats, 5));
  const auto out = mnt / "out";
  auto r = run_command(acquire(plan, out, false), 120s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));
  const auto written = check_outputs(out, 0);
  EXPECT_LT(written, static_cast<std::size_t>(repeats));
  // Space again (the operator cleared the disk): the run resumes and completes.
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT, "size=64m"), 0) << std::strerror(errno);
  auto rest = run_command(acquire(plan, out, true), 120s);
  EXPECT_EQ(rest.exit_code, 0) << rest.output;
  check_outputs(out, repeats);
}

// The output folder turns read-only during the run (a read-only bind mount over it, as a
// remounted or write-protected share would be): the next spectrum cannot be written, the run
// stops with the laser off and says why, what was written stays, and --resume completes once
// the folder is writable again.
TEST(AcquireProcess, OutputFolderTurningReadOnlyStopsTheRunAndResumeCompletes) {
  SimLaser sim;
  ASSERT_GT(sim.port, 0);
  TempDir dir;
  constexpr int repeats = 12;
  const auto plan = write_plan(dir, plan_text(sim.uri, repeats, 30));
  const auto out = dir / "out";
  struct Unmount {
    fs::path p;
    bool mounted = false;
    ~Unmount() {
      if (mounted) ::umount2(p.c_str(), MNT_DETACH);
    }
  } unmount{out};
  {
    ChildProcess p(acquire(plan, out, false));
    ASSERT_TRUE(p.wait_for("[3/12]", 60s)) << p.output();
    if (::mount(out.c_str(), out.c_str(), nullptr, MS_BIND, nullptr) != 0)
      RAMANBENCH_MISSING("a bind mount for the read-only folder test (" << std::strerror(errno) << ")");
    unmount.mounted = true;
    ASSERT_EQ(::mount(nullptr, out.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr), 0)
        << std::strerror(errno);
    const auto rc = p.wait(30s);
    ASSERT_TRUE(rc);
    EXPECT_EQ(*rc, 1) << p.output();
    EXPECT_NE(p.output().find("Read-only file system"), std::string::npos) << p.output();
    EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));  // emission off, no fault
  }
  ASSERT_EQ(::umount2(out.c_str(), MNT_DETACH), 0) << std::strerror(errno);
  unmount.mounted = false;
  const auto written = check_outputs(out, 0);
  EXPECT_GE(written, 3u);
  EXPECT_LT(written, static_cast<std::size_t>(repeats));
  auto r = run_command(acquire(plan, out, true), 120s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  check_outputs(out, repeats);
}

TEST(AcquireProcess, UncreatableOutputFolderFailsBeforeTheLaserEmits) {
  SimLaser sim;
  ASSERT_GT(sim.port, 0);
  TempDir dir;
  const auto plan = write_plan(dir, plan_text(sim.uri, 2, 5));
  std::ofstream(dir / "a-file") << "x";
  auto r = run_command(acquire(plan, dir / "a-file" / "out", false), 60s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("a-file/out: cannot create the output folder"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(sim.state_and_faults(), std::make_pair(k_armed, 0));
}

TEST(AcquireProcess, BadPlanAndUsageErrors) {
  TempDir dir;
  auto text = plan_text("sim:laser", 2, 5);
  text.replace(text.find("formats = "), 10, "format = ");
  const auto plan = write_plan(dir, text);
  auto r = run_command(acquire(plan, dir / "out", false));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("plan.toml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("output.format"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  auto usage = run_command({RAMANBENCH_BIN, "acquire", "--plan", plan.string()});
  EXPECT_EQ(usage.exit_code, 2) << usage.output;
  auto resume_nothing =
      run_command(acquire(write_plan(dir, plan_text("sim:laser?warmup_ms=0", 2, 5)), dir / "none", true));
  EXPECT_EQ(resume_nothing.exit_code, 1) << resume_nothing.output;
  EXPECT_NE(resume_nothing.output.find("nothing to resume"), std::string::npos) << resume_nothing.output;
}

// A series step killed part-way is continued by --resume after its last complete frame, in
// either format (issue 16): the finished file holds the planned frames once, in sequence, and
// a file that cannot be continued stops the run with the reason and exit code 1.
TEST(AcquireProcess, KilledSeriesIsContinuedByResume) {
  constexpr int frames = 3000;
  for (const std::string format : {"h5", "csv"}) {
    TempDir dir;
    auto text = plan_text("sim:laser?warmup_ms=0", 1, 1);
    text.replace(text.find("repeats = 1"), 11,
                 fmt::format("repeats = 1\nseries_frames = {}\nseries_format = \"{}\"", frames, format));
    const auto plan = write_plan(dir, text);
    const auto out = dir / "out";
    const fs::path series = out / (format == "h5" ? "PS_ex785.00nm_r001.h5" : "PS_ex785.00nm_r001.series.csv");
    ChildProcess p(acquire(plan, out, false));
    // Killed once a few blocks are on disk (a block of 64 frames of 2048 pixels is ~1 MB).
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    std::error_code ec;
    while (std::chrono::steady_clock::now() < deadline &&
           !(fs::exists(series, ec) && fs::file_size(series, ec) > 3'000'000))
      std::this_thread::sleep_for(2ms);
    p.signal(SIGKILL);
    ASSERT_EQ(p.wait(20s), 128 + SIGKILL) << format << ": " << p.output();
    ASSERT_TRUE(fs::exists(series)) << format << ": " << p.output();

    auto r = run_command(acquire(plan, out, true), 120s);
    ASSERT_EQ(r.exit_code, 0) << format << ": " << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        r.output, m, std::regex("continued " + series.filename().string() + " after its ([0-9]+) complete frames")))
        << format << ": " << r.output;
    const auto kept = std::stoul(m[1]);
    EXPECT_GT(kept, 0u) << format;
    EXPECT_LT(kept, static_cast<unsigned long>(frames)) << format;
    auto c = core::series::read_series(series);
    ASSERT_TRUE(c) << format << ": " << c.error().what();
    const bool drops = r.output.find("dropped") != std::string::npos;
    if (!drops) {
      ASSERT_EQ(c->frames(), static_cast<std::size_t>(frames)) << format << ": " << r.output;
    }
    for (std::size_t i = 1; i < c->frames(); ++i) {
      ASSERT_GT(c->seq[i], c->seq[i - 1]) << format << " row " << i;
      ASSERT_GE(c->t_s[i], c->t_s[i - 1]) << format << " row " << i;
      if (!drops) {
        ASSERT_EQ(c->seq[i], i) << format;
      }
    }
    // The continued rows come after the kept ones in time: a second run, not a restart at 0.
    EXPECT_GT(c->t_s[kept], c->t_s[kept - 1]) << format;

    // In its place a series of another unit: the run stops, says why and what to do.
    TempDir other;
    const auto out2 = other / "out";
    ChildProcess q(acquire(plan, out2, false));
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < until && !fs::exists(out2 / "journal.jsonl", ec))
      std::this_thread::sleep_for(2ms);
    q.signal(SIGKILL);
    (void)q.wait(20s);
    fs::remove(out2 / series.filename(), ec);
    core::series::SeriesMetadata foreign;
    foreign.x = {500.0, 501.0, 502.0};
    foreign.integration_ms = 1;
    auto w = core::series::open_series_writer(
        format == "h5" ? core::series::SeriesFormat::hdf5 : core::series::SeriesFormat::csv, out2 / series.filename(),
        foreign);
    ASSERT_TRUE(w) << w.error().what();
    ASSERT_TRUE((*w)->close());
    auto refused = run_command(acquire(plan, out2, true), 60s);
    EXPECT_EQ(refused.exit_code, 1) << format << ": " << refused.output;
    EXPECT_NE(
        refused.output.find(series.filename().string() +
                            ": cannot continue the series: the file has 3 pixels, the device 2048 (move the file away"),
        std::string::npos)
        << format << ": " << refused.output;
  }
}
