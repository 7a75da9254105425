// `ramanbench laser --uri URI status [--json] | arm | on [--power MW] [--for S] | off |
// set-power MW | set-wavelength NM`. `status` only observes (never writes); `on` emits only
// while it runs: heartbeat, one status line per 0.5 s, emission off at Ctrl-C, SIGTERM, --for
// or any fault.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <thread>

#include "cli/commands.hpp"
#include "cli/paths.hpp"
#include "ramanbench/core/laser_worker.hpp"
#include "ramanbench/core/signal_guard.hpp"
#include "ramanbench/instruments/laser_factory.hpp"

namespace ramanbench::cli {
namespace {

using namespace instruments;

struct LaserArgs {
  std::string uri;
  std::string action;
  double value = std::numeric_limits<double>::quiet_NaN();
  bool json = false;
  double for_s = 0.0;
  double power_mw = std::numeric_limits<double>::quiet_NaN();
};

LaserOpenOptions open_options(bool observe) {
  LaserOpenOptions o;
  o.profile_dir = assets_dir() / "devices";
  o.observe_only = observe;
  return o;
}

std::string opt(const std::optional<double>& v, const char* unit) {
  return v ? fmt::format("{:.1f} {}", *v, unit) : "n/a";
}

void print_status(const LaserStatus& s, const LaserIdentity& id, bool json) {
  if (json) {
    nlohmann::json j;
    j["state"] = std::string(to_string(s.state));
    auto put = [&](const char* k, const std::optional<double>& v) {
      j[k] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    put("actual_power_mw", s.actual_power_mw);
    put("actual_wavelength_nm", s.actual_wavelength_nm);
    put("diode_temp_c", s.diode_temp_c);
    put("tec_temp_c", s.tec_temp_c);
    j["interlock_closed"] = s.interlock_closed ? nlohmann::json(*s.interlock_closed) : nlohmann::json(nullptr);
    j["shutter_open"] = s.shutter_open;
    j["diode_current_on"] = s.diode_current_on;
    j["tec_stable"] = s.tec_stable;
    j["fault_bits"] = s.fault_bits;
    j["faults"] = describe_faults(s.fault_bits);
    j["model"] = id.model;
    j["firmware"] = id.firmware;
    j["max_power_mw"] = id.max_power_mw;
    j["tune_min_nm"] = id.tune_min_nm;
    j["tune_max_nm"] = id.tune_max_nm;
    j["device_watchdog"] = id.has_watchdog;
    fmt::print("{}\n",
               j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));  // register text need not be UTF-8
    return;
  }
  fmt::print("state {}  power {}  wavelength {}  diode {}  tec {}  interlock {}  faults {}{}\n", to_string(s.state),
             opt(s.actual_power_mw, "mW"),
             s.actual_wavelength_nm ? fmt::format("{:.3f} nm", *s.actual_wavelength_nm) : "n/a",
             opt(s.diode_temp_c, "C"), opt(s.tec_temp_c, "C"),
             s.interlock_closed ? (*s.interlock_closed ? "closed" : "OPEN") : "not readable",
             describe_faults(s.fault_bits), id.has_watchdog ? "" : "  (no device watchdog)");
}

int run_on(const LaserArgs& a) {
  double power = a.power_mw;
  if (std::isnan(power)) {  // use what `set-power` left on the device
    auto probe = open_laser(a.uri, open_options(true));
    if (!probe) return report_error("laser", probe.error().message);
    if (auto c = (*probe)->connect(); !c) return report_error("laser", c.error().message);
    auto p = (*probe)->power_setpoint_mw();
    if (!p) return report_error("laser", p.error().message);
    power = *p;
    if (power <= 0.0)
      return report_error("laser", fmt::format("{}: no power set-point (use --power MW or set-power first)", a.uri));
  }
  auto laser = open_laser(a.uri, open_options(false));
  if (!laser) return report_error("laser", laser.error().message);
  core::SignalGuard guard;
  core::LaserWorker worker(std::move(*laser), SteadyClock::instance());
  if (auto s = worker.start(); !s) return report_error("laser", s.error().message);
  auto step = [&](core::LaserCommandKind k, double v) { return worker.submit(k, v).get(); };
  if (auto r = step(core::LaserCommandKind::set_power_mw, power); !r) return report_error("laser", r.error().message);
  (void)step(core::LaserCommandKind::arm, 0.0);
  // The device arms itself once its preconditions hold (TEC stable); give it a moment.
  const auto arm_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (worker.snapshot()->status.state != LaserState::armed && std::chrono::steady_clock::now() < arm_deadline &&
         !core::SignalGuard::stop_requested()) {
    worker.renew_lease();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (auto r = step(core::LaserCommandKind::enable_emission, 0.0); !r) return report_error("laser", r.error().message);
  fmt::print("emission requested at {:.1f} mW; Ctrl-C to stop\n", power);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  auto next_print = start;
  int rc = 0;
  for (;;) {
    worker.renew_lease();
    const auto snap = worker.snapshot();
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_print) {
      print_status(snap->status, snap->identity, false);
      std::fflush(stdout);
      next_print = now + std::chrono::milliseconds(500);
    }
    if (!snap->emission_requested) {
      rc = report_error("laser", fmt::format("{}: emission stopped: {}", a.uri, snap->shutdown_reason));
      break;
    }
    if (core::SignalGuard::stop_requested()) break;
    if (a.for_s > 0.0 && now - start >= std::chrono::duration<double>(a.for_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // "emission off" only once a status read after the off command shows it.
  auto off = worker.stop_verified();
  if (!off)
    return report_error(
        "laser", fmt::format("{}: laser state UNKNOWN: the device stopped answering ({}); check the laser", a.uri,
                             off.error().message));
  fmt::print("emission off (laser reports {})\n", to_string(off->state));
  return rc;
}

int run_laser(const LaserArgs& a) {
  if (a.action == "on") return run_on(a);
  const bool observe = a.action == "status";
  auto laser = open_laser(a.uri, open_options(observe));
  if (!laser) return report_error("laser", laser.error().message);
  auto& l = **laser;
  if (auto c = l.connect(); !c) return report_error("laser", c.error().message);
  Result<void> r{};
  if (a.action == "arm") r = l.arm();
  if (a.action == "off") r = l.disable_emission();
  if (a.action == "set-power") r = l.set_power_mw(a.value);
  if (a.action == "set-wavelength") r = l.set_wavelength_nm(a.value);
  if (!r) return report_error("laser", r.error().message);
  auto st = l.status();
  if (!st) return report_error("laser", st.error().message);
  print_status(*st, l.identity(), a.json);
  l.disconnect();
  return 0;
}

}  // namespace

void add_laser_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<LaserArgs>();
  CLI::App* cmd = root.add_subcommand("laser", "Control a laser: status, arm, on, off, set-power, set-wavelength");
  cmd->add_option("--uri", args->uri, "sim:laser, modbus-tcp://HOST:PORT?unit=1&profile=NAME, modbus-rtu:///dev/tty...")
      ->required();
  cmd->require_subcommand(1);
  auto* status = cmd->add_subcommand("status", "Print the status snapshot (observes only, never writes)");
  status->add_flag("--json", args->json, "As one JSON object");
  cmd->add_subcommand("arm", "Clear latched faults whose cause is gone (the laser arms when ready)");
  auto* on = cmd->add_subcommand("on", "Emit while this command runs (heartbeat; off at Ctrl-C, SIGTERM or --for)");
  on->add_option("--for", args->for_s, "Stop after SECONDS")->check(k_positive);
  on->add_option("--power", args->power_mw, "Power set-point in mW (default: the device's current set-point)");
  cmd->add_subcommand("off", "Switch emission off (verified by read-back)");
  cmd->add_subcommand("set-power", "Set the power in mW")->add_option("MW", args->value, "Power in mW")->required();
  cmd->add_subcommand("set-wavelength", "Set the wavelength in nm")
      ->add_option("NM", args->value, "Wavelength in nm")
      ->required();
  cmd->callback([args, cmd, &run] {
    args->action = cmd->get_subcommands().front()->get_name();
    run = [args] { return run_laser(*args); };
  });
}

}  // namespace ramanbench::cli
