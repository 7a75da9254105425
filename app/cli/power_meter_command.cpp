// `ramanbench power-meter --uri URI [--usb-trace FILE] info | read [--count N] [--wavelength-nm W | --frequency-mhz F]
// [--fast]`: lets an operator check a HID power sensor (or the simulated one): identity, then
// readings at the poll rate in mW and dBm.
#include <fmt/core.h>

#include <cmath>
#include <memory>

#include "cli/commands.hpp"
#include "ramanbench/instruments/power_meter.hpp"

namespace ramanbench::cli {
namespace {

struct PowerMeterArgs {
  std::string uri;
  int count = 1;
  double wavelength_nm = 0;
  unsigned frequency_mhz = 0;
  bool fast = false;
  double poll_hz = 5;
  std::string usb_trace;
};

// Opens the URI with --usb-trace's sink when one is given.
Result<std::unique_ptr<instruments::PowerMeter>> open_device(const PowerMeterArgs& a) {
  auto sink = open_usb_trace(a.usb_trace);
  if (!sink) return tl::unexpected(sink.error());
  instruments::PowerMeterOpenOptions o;
  o.usb_trace = *sink;
  return instruments::open_power_meter(a.uri, o);
}

int run_info(const PowerMeterArgs& a) {
  auto dev = open_device(a);
  if (!dev) return report_error("power-meter", dev.error().message);
  auto& m = **dev;
  const auto& id = m.identity();
  fmt::print("uri: {}\nvendor: {}\nmodel: {}\nserial: {}\nfirmware: {}\nusb id: {:04x}:{:04x}\nprofile: {}\nmode: {}\n",
             a.uri, id.vendor, id.model, id.serial, id.firmware, id.vendor_id, id.product_id,
             instruments::to_string(m.profile()), instruments::to_string(m.mode()));
  auto t = m.temperature_c();
  if (!t) return report_error("power-meter", t.error().message);
  fmt::print("sensor temperature: {:.2f} degC\n", *t);
  return 0;
}

int run_read(const PowerMeterArgs& a) {
  if (a.count < 1) return report_error("power-meter", "--count must be at least 1");
  if (!(a.poll_hz > 0 && a.poll_hz <= 100)) return report_error("power-meter", "--poll-hz must be in (0, 100]");
  if (a.wavelength_nm != 0 && a.frequency_mhz != 0)
    return report_error("power-meter", "give --wavelength-nm or --frequency-mhz, not both");
  auto dev = open_device(a);
  if (!dev) return report_error("power-meter", dev.error().message);
  auto& m = **dev;
  if (a.wavelength_nm != 0)
    if (auto r = m.set_wavelength_nm(a.wavelength_nm); !r)
      return report_error("power-meter", "--wavelength-nm: " + r.error().message);
  if (a.frequency_mhz != 0)
    if (auto r = m.set_frequency_mhz(a.frequency_mhz); !r)
      return report_error("power-meter", "--frequency-mhz: " + r.error().message);
  if (a.fast)
    if (auto r = m.set_mode(instruments::PowerMeterMode::fast); !r)
      return report_error("power-meter", r.error().message);
  m.set_poll_interval(
      std::chrono::duration_cast<instruments::Clock::Duration>(std::chrono::duration<double>(1.0 / a.poll_hz)));
  for (int k = 1; k <= a.count; ++k) {
    auto r = m.read_power();
    if (!r) return report_error("power-meter", r.error().message);
    fmt::print("{} {:.6g} mW ({:.2f} dBm) [{} {}, word {}]\n", r->timestamp_utc, r->power_mw, r->power_dbm,
               m.identity().model, instruments::to_string(m.mode()), m.calibration_word());
  }
  return 0;
}

}  // namespace

void add_power_meter_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<PowerMeterArgs>();
  CLI::App* cmd = root.add_subcommand("power-meter",
                                      "Check a HID power sensor (hid://20ce:0011, Mini-Circuits PWR-SEN) "
                                      "or the simulated one (sim:power-meter)");
  cmd->add_option("--uri", args->uri,
                  "Power meter URI, e.g. hid://20ce:0011?serial=S or "
                  "sim:power-meter?coupling=0.8&noise_mw=0.05&laser=785:100")
      ->required();
  cmd->add_option("--usb-trace", args->usb_trace,
                  "Write every HID report written and read (bytes, status, time) to FILE (docs/protocols.md)");
  cmd->require_subcommand(1);
  CLI::App* info = cmd->add_subcommand("info", "Print model, serial, firmware, profile, mode and sensor temperature");
  info->callback([args, &run] { run = [args] { return run_info(*args); }; });
  CLI::App* read = cmd->add_subcommand("read", "Read the power (mW and dBm) at the poll rate");
  read->add_option("--count", args->count, "Number of readings (default 1)");
  read->add_option("--wavelength-nm", args->wavelength_nm, "Calibration wavelength (profile optical)");
  read->add_option("--frequency-mhz", args->frequency_mhz, "Calibration frequency (profile rf, 1-6000 MHz)");
  read->add_option("--poll-hz", args->poll_hz, "Readings per second (default 5)");
  read->add_flag("--fast", args->fast, "Fast mode instead of low-noise");
  read->callback([args, &run] { run = [args] { return run_read(*args); }; });
}

}  // namespace ramanbench::cli
