// `ramanbench sim laser (--modbus-tcp HOST:PORT | --modbus-rtu PATH) [--watchdog-ms N]
// [--warmup-ms N] [--tune-range-nm MIN:MAX] [--fault SPEC]...`: the RBL-1 laser as a real Modbus server. Faults at run
// time: one SPEC per line on standard input (e.g. `echo interlock-open > fifo` with stdin a FIFO).
#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include "cli/commands.hpp"
#include "ramanbench/core/signal_guard.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"
#include "ramanbench/instruments/tcp_address.hpp"

namespace ramanbench::cli {
namespace {

struct SimArgs {
  std::string tcp;
  std::string rtu;
  int watchdog_ms = 2000;
  int warmup_ms = 2000;
  int unit = 1;
  bool allow_remote = false;
  std::vector<std::string> faults;
  std::string tune_range_nm;      // "MIN:MAX", reported in TUNE_MIN/TUNE_MAX (IR11-14)
  double tune_rate_nm_per_s = 0;  // 0: the model's default
  double wavelength_nm = 0;       // 0: the model's default
};

int run_sim_laser(const SimArgs& a) {
  using namespace instruments;
  std::vector<SimFault> faults;
  for (const auto& spec : a.faults) {
    auto f = parse_sim_fault(spec);
    if (!f) return report_error("sim laser", "--fault " + f.error().message);
    faults.push_back(*f);
  }
  LaserSimConfig config;
  config.watchdog_timeout = std::chrono::milliseconds(a.watchdog_ms);
  config.warmup = std::chrono::milliseconds(a.warmup_ms);
  if (!a.tune_range_nm.empty()) {
    // A tunable source over the excitation sweep (e.g. 320:1100 for 325, 735 and 1100 nm).
    double lo = 0, hi = 0;
    char tail = 0;
    if (std::sscanf(a.tune_range_nm.c_str(), "%lf:%lf%c", &lo, &hi, &tail) != 2 || !(lo > 0) || !(hi >= lo) ||
        hi > 4000)
      return report_error(
          "sim laser",
          fmt::format("--tune-range-nm '{}': expected MIN:MAX in nm, 0 < MIN <= MAX <= 4000", a.tune_range_nm));
    config.tune_min_nm = lo;
    config.tune_max_nm = hi;
    if (config.wavelength_nm < lo || config.wavelength_nm > hi) config.wavelength_nm = lo;
  }
  if (a.wavelength_nm > 0) {
    if (a.wavelength_nm < config.tune_min_nm || a.wavelength_nm > config.tune_max_nm)
      return report_error("sim laser", fmt::format("--wavelength-nm {}: outside the tune range {} ... {} nm",
                                                   a.wavelength_nm, config.tune_min_nm, config.tune_max_nm));
    config.wavelength_nm = a.wavelength_nm;
  }
  if (a.tune_rate_nm_per_s > 0) config.tune_rate_nm_per_s = a.tune_rate_nm_per_s;
  ModbusSimServer server(config, a.unit);
  std::string where;
  if (!a.tcp.empty()) {
    const auto colon = a.tcp.rfind(':');
    if (colon == std::string::npos)
      return report_error("sim laser", fmt::format("--modbus-tcp '{}': expected HOST:PORT", a.tcp));
    const std::string host = a.tcp.substr(0, colon);
    const std::string port = a.tcp.substr(colon + 1);
    if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
        std::stoul(port) > 65535)
      return report_error("sim laser", fmt::format("--modbus-tcp '{}': port must be 0 ... 65535", a.tcp));
    // Loopback is every address the name resolves to lying in 127.0.0.0/8 or ::1.
    auto addresses = resolve_tcp(host, 0);
    if (!addresses)
      return report_error("sim laser", fmt::format("--modbus-tcp '{}': {}", a.tcp, addresses.error().message));
    for (const auto& address : *addresses)
      if (!address.loopback() && !a.allow_remote)
        return report_error(
            "sim laser",
            fmt::format("--modbus-tcp '{}': {} is not a loopback address (127.0.0.0/8, ::1); "
                        "binding to it needs --allow-remote",
                        a.tcp,
                        host.empty() ? std::string("the wildcard ") + address.host_text() : address.host_text()));
    auto l = server.listen_tcp(host, static_cast<unsigned>(std::stoul(port)));
    if (!l) return report_error("sim laser", l.error().message);
    where = fmt::format("modbus-tcp://{}?unit={}&profile=ramanbench-laser", *l, a.unit);
  } else {
    auto p = server.open_pty(a.rtu);
    if (!p) return report_error("sim laser", p.error().message);
    where = fmt::format("modbus-rtu://{}?unit={} ({})", a.rtu, a.unit, *p);
  }
  for (const auto& f : faults) server.inject(f);
  fmt::print("ramanbench sim laser: listening on {}\n", where);
  fmt::print("ramanbench sim laser: watchdog {} ms, warm-up {} ms; faults on stdin, one per line\n", a.watchdog_ms,
             a.warmup_ms);
  std::fflush(stdout);
  core::SignalGuard guard;
  std::atomic<bool> stop{false};
  // Stop on SIGINT/SIGTERM; `exit` faults end the process at once, like a crash.
  std::thread watcher([&] {
    while (!stop) {
      if (core::SignalGuard::stop_requested()) stop = true;
      if (server.exit_requested()) {
        std::fflush(stdout);
        ::_exit(3);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  server.run(stop, STDIN_FILENO);
  if (server.exit_requested()) {
    std::fflush(stdout);
    ::_exit(3);
  }
  stop = true;
  watcher.join();
  server.stop();
  fmt::print("ramanbench sim laser: stopped\n");
  return 0;
}

}  // namespace

void add_sim_command(CLI::App& root, CommandRun& run) {
  CLI::App* sim = root.add_subcommand("sim", "Run a simulated instrument as a real server");
  sim->require_subcommand(1);
  auto args = std::make_shared<SimArgs>();
  CLI::App* laser = sim->add_subcommand("laser", "The RBL-1 laser as a Modbus server (libmodbus), faults injectable");
  auto* tcp =
      laser->add_option("--modbus-tcp", args->tcp,
                        "Listen on HOST:PORT: a name or address ([::1] for IPv6); port 0: any free port, printed");
  auto* rtu = laser->add_option("--modbus-rtu", args->rtu, "Serve RTU on a new pty, symlinked at PATH");
  tcp->excludes(rtu);
  rtu->excludes(tcp);
  laser->add_option("--watchdog-ms", args->watchdog_ms, "Device watchdog timeout (HR4 default)")
      ->check(CLI::Range(200, 10000));
  laser->add_option("--warmup-ms", args->warmup_ms, "Warm-up time (HR6 default)")->check(CLI::Range(0, 60000));
  laser->add_option("--tune-range-nm", args->tune_range_nm, "Tunable range MIN:MAX in nm (default 770:800)");
  laser->add_option("--tune-rate-nm-per-s", args->tune_rate_nm_per_s, "Tuning speed (default 10 nm/s)")
      ->check(CLI::Range(0.01, 100000.0));
  laser->add_option("--wavelength-nm", args->wavelength_nm,
                    "Wavelength at power-up (default 785, or MIN of the range)");
  laser->add_option("--unit", args->unit, "Modbus unit id")->check(CLI::Range(1, 247));
  laser->add_flag("--allow-remote", args->allow_remote, "Allow binding to a non-loopback address");
  laser->add_option("--fault", args->faults,
                    "Inject NAME[=VALUE][@AFTER_MS]: interlock-open, interlock-close, overtemp, overtemp-clear, hang, "
                    "resume, late=MS, drop, exit (repeatable)");
  laser->callback([args, &run, laser] {
    if (args->tcp.empty() && args->rtu.empty()) throw CLI::RequiredError("--modbus-tcp or --modbus-rtu");
    (void)laser;
    run = [args] { return run_sim_laser(*args); };
  });
}

}  // namespace ramanbench::cli
