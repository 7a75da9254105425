// `ramanbench spectrometer --uri URI [--usb-trace FILE] info [--json] | eeprom --out FILE |
// acquire --integration-ms N [--count K] --out FILE`: identity and calibration of a real or
// simulated spectrometer, its EEPROM as the vendor's read command returns it, and acquisitions
// written in the project's formats with the x axis in nm.
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/instruments/usb_uri.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::cli {
namespace {

struct SpectrometerArgs {
  std::string uri;
  double integration_ms = 0;
  int count = 1;
  int averages = 1;
  std::string out;
  std::string format;
  bool dark = false;
  bool nonlinearity = false;
  double laser_mw = 0;
  std::string usb_trace;
  bool json = false;
};

// Opens the URI with --usb-trace's sink when one is given.
Result<std::unique_ptr<instruments::Spectrometer>> open_device(const SpectrometerArgs& a) {
  auto sink = open_usb_trace(a.usb_trace);
  if (!sink) return tl::unexpected(sink.error());
  instruments::SpectrometerOpenOptions o;
  o.usb_trace = *sink;
  return instruments::open_spectrometer(a.uri, o);
}

int print_info_json(const SpectrometerArgs& a, instruments::Spectrometer& s) {
  const auto& id = s.identity();
  const auto lim = s.integration_limits();
  nlohmann::ordered_json j;
  j["uri"] = a.uri;
  j["vendor"] = id.vendor;
  j["model"] = id.model;
  j["serial"] = id.serial;
  j["firmware"] = id.firmware;
  j["usb_id"] = fmt::format("{:04x}:{:04x}", id.vendor_id, id.product_id);
  j["pixels"] = s.pixel_count();
  j["wavelength_coeffs"] = s.wavelength_coeffs();
  j["excitation_nm"] = s.excitation_nm() ? nlohmann::ordered_json(*s.excitation_nm()) : nlohmann::ordered_json(nullptr);
  j["saturation_counts"] =
      s.saturation_counts() ? nlohmann::ordered_json(*s.saturation_counts()) : nlohmann::ordered_json(nullptr);
  j["integration_min_ms"] = static_cast<double>(lim.min.count()) / 1000.0;
  // The largest integration the unit accepts (the interface's bound is exclusive).
  j["integration_max_ms"] = static_cast<double>(lim.max.count() - 1) / 1000.0;
  if (auto range = s.cooler_range_c()) {
    j["tec_min_degC"] = range->first;
    j["tec_max_degC"] = range->second;
  }
  fmt::print("{}\n",
             j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace));  // EEPROM text need not be UTF-8
  return 0;
}

int run_eeprom(const SpectrometerArgs& a) {
  auto dev = open_device(a);
  if (!dev) return report_error("spectrometer", dev.error().message);
  auto dump = (*dev)->eeprom_dump();
  if (!dump) return report_error("spectrometer", dump.error().message);
  const std::string bytes(dump->begin(), dump->end());
  if (auto w = write_file_atomic(a.out, bytes); !w) return report_error("spectrometer", w.error().message);
  fmt::print("{} {}: {} EEPROM bytes -> {}\n", (*dev)->identity().model, (*dev)->identity().serial, dump->size(),
             a.out);
  return 0;
}

int run_info(const SpectrometerArgs& a) {
  auto dev = open_device(a);
  if (!dev) return report_error("spectrometer", dev.error().message);
  auto& s = **dev;
  if (a.json) return print_info_json(a, s);
  const auto& id = s.identity();
  fmt::print("uri: {}\nvendor: {}\nmodel: {}\nserial: {}\nfirmware: {}\nusb id: {:04x}:{:04x}\npixels: {}\n", a.uri,
             id.vendor, id.model, id.serial, id.firmware, id.vendor_id, id.product_id, s.pixel_count());
  fmt::print("wavelength coefficients (nm, lambda = sum c_i px^i):");
  for (std::size_t i = 0; i < s.wavelength_coeffs().size(); ++i) fmt::print(" c{}={:.7g}", i, s.wavelength_coeffs()[i]);
  const auto wl = s.wavelengths_nm();
  fmt::print("\nwavelength range: {:.3f} - {:.3f} nm\n", wl.front(), wl.back());
  const auto lim = s.integration_limits();
  fmt::print("integration: {} us (limits {} us <= t < {} us)\n", s.integration().count(), lim.min.count(),
             lim.max.count());
  if (auto sat = s.saturation_counts()) fmt::print("saturation: {:.0f} counts\n", *sat);
  if (auto ex = s.excitation_nm()) fmt::print("excitation: {:.2f} nm\n", *ex);
  if (auto t = s.detector_temperature_c()) fmt::print("detector temperature: {:.2f} degC\n", *t);
  if (auto* laser = s.builtin_laser()) {
    auto il = laser->interlock();
    const char* state = !il                                                   ? "unreadable (error)"
                        : *il == instruments::InterlockState::closed_may_fire ? "closed (may fire)"
                        : *il == instruments::InterlockState::open            ? "open"
                                                                              : "not readable";
    fmt::print("laser: built-in, max {:.0f} mW, interlock {}\n", laser->max_power_mw(), state);
  }
  return 0;
}

std::filesystem::path numbered(const std::filesystem::path& out, int index, int count) {
  if (count == 1) return out;
  auto p = out;
  p.replace_filename(fmt::format("{}_{:04d}{}", out.stem().string(), index, out.extension().string()));
  return p;
}

int run_acquire(const SpectrometerArgs& a) {
  std::string fmt_name = a.format;
  if (fmt_name.empty()) {
    fmt_name = std::filesystem::path(a.out).extension().string();
    if (!fmt_name.empty()) fmt_name.erase(0, 1);
    if (fmt_name.empty() || !spectra::parse_file_format(fmt_name)) fmt_name = "csv";
  }
  const auto format = spectra::parse_file_format(fmt_name);
  if (!format)
    return report_error("spectrometer", fmt::format("--format: unknown format '{}' (csv, jdx or json)", fmt_name));
  if (!(a.integration_ms > 0) || !std::isfinite(a.integration_ms))
    return report_error("spectrometer", "--integration-ms must be a positive number of milliseconds");
  if (a.count < 1) return report_error("spectrometer", "--count must be at least 1");
  auto dev = open_device(a);
  if (!dev) return report_error("spectrometer", dev.error().message);
  auto& s = **dev;
  const auto us = std::llround(a.integration_ms * 1000.0);
  if (auto r = s.set_integration(instruments::Microseconds(us)); !r)
    return report_error("spectrometer", r.error().message);
  if (auto r = s.set_averaging(a.averages); !r) return report_error("spectrometer", "--averages: " + r.error().message);
  auto* laser = s.builtin_laser();
  if (a.laser_mw > 0) {
    if (!laser) return report_error("spectrometer", "--laser-mw: " + s.identity().model + " has no built-in laser");
    if (auto r = laser->set_power_mw(a.laser_mw); !r)
      return report_error("spectrometer", "--laser-mw: " + r.error().message);
    if (auto r = laser->set_enabled(true); !r) return report_error("spectrometer", "--laser-mw: " + r.error().message);
  }
  // The built-in laser is switched off on every way out of this function.
  struct LaserOff {
    instruments::BuiltinLaser* l;
    ~LaserOff() {
      if (l) (void)l->set_enabled(false);
    }
  } laser_off{a.laser_mw > 0 ? laser : nullptr};
  std::string sample;
  std::optional<double> sim_excitation_nm;  // an Ocean simulator's bench laser (the device cannot know it)
  if (auto u = instruments::parse_spectrometer_uri(a.uri)) {
    sample = u->param("sample").value_or(u->kind == instruments::SpectrometerUri::Kind::sim ? "polystyrene" : "");
    if (u->kind == instruments::SpectrometerUri::Kind::sim && !s.excitation_nm()) {
      sim_excitation_nm = instruments::default_sim_laser(u->sim_model).wavelength_nm;
      if (auto l = u->param("laser"))
        if (auto spec = instruments::parse_laser_spec(*l); spec && spec->wavelength_nm > 0)
          sim_excitation_nm = spec->wavelength_nm;
    }
  }
  for (int k = 1; k <= a.count; ++k) {
    auto f = s.acquire({a.dark, a.nonlinearity});
    if (!f) return report_error("spectrometer", f.error().message);
    auto sp = instruments::to_spectrum(s, *f, sample);
    sp.meta.software_version = std::string(k_software);
    sp.meta.extra["uri"] = a.uri;
    if (a.laser_mw > 0) sp.meta.laser_power_mw = a.laser_mw;
    if (!sp.meta.excitation_nm) sp.meta.excitation_nm = sim_excitation_nm;
    const auto path = numbered(a.out, k, a.count);
    if (auto w = spectra::write_spectrum(path, sp, *format); !w) return report_error("spectrometer", w.error().message);
    double peak = 0;
    for (double v : f->counts) peak = std::max(peak, v);
    fmt::print("{}: {} pixels, {:.3f} ms x {}, max {:.0f} counts, {} saturated -> {} [{}]\n", s.identity().model,
               sp.size(), a.integration_ms, f->averaged, peak, f->saturated_pixels, path.string(),
               spectra::to_string(*format));
  }
  if (s.bad_frames() > 0) fmt::print("{} bad frames from the device were dropped\n", s.bad_frames());
  return 0;
}

}  // namespace

void add_spectrometer_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<SpectrometerArgs>();
  CLI::App* cmd = root.add_subcommand("spectrometer",
                                      "Query or acquire from a USB spectrometer (usb://VID:PID) or a "
                                      "simulated one (sim:usb2000plus, sim:usb4000, sim:wasatch-785)");
  cmd->add_option("--uri", args->uri, "Spectrometer URI, e.g. usb://2457:101e or sim:usb2000plus?sample=polystyrene")
      ->required();
  cmd->add_option("--usb-trace", args->usb_trace,
                  "Write every USB transfer (direction, request, bytes, status, time) to FILE (docs/protocols.md)");
  cmd->require_subcommand(1);
  CLI::App* info = cmd->add_subcommand("info", "Print identity, pixel count and wavelength coefficients");
  info->add_flag("--json", args->json,
                 "As JSON: model, serial, pixels, wavelength_coeffs, excitation_nm, saturation_counts, "
                 "integration_min_ms, integration_max_ms, tec_min_degC, tec_max_degC");
  info->callback([args, &run] { run = [args] { return run_info(*args); }; });
  CLI::App* eeprom = cmd->add_subcommand("eeprom",
                                         "Write the unit's EEPROM as its read command returns it (Wasatch: pages "
                                         "0-7, 512 bytes; Ocean: the 17-byte replies for slots 0-19, 340 bytes)");
  eeprom->add_option("--out", args->out, "Dump file (sim:...?eeprom=FILE loads it)")->required();
  eeprom->callback([args, &run] { run = [args] { return run_eeprom(*args); }; });
  CLI::App* acq = cmd->add_subcommand("acquire", "Acquire spectra and write them (x axis in nm)");
  acq->add_option("--integration-ms", args->integration_ms, "Integration time in ms (fractions allowed)")->required();
  acq->add_option("--count", args->count, "Number of spectra (files get _0001, _0002, ... when > 1)");
  acq->add_option("--averages", args->averages, "Scans averaged into each spectrum");
  acq->add_option("--out", args->out, "Output file (written atomically)")->required();
  acq->add_option("--format", args->format, "csv, jdx or json (default: from the file extension, else csv)");
  acq->add_option("--laser-mw", args->laser_mw, "Built-in laser (Wasatch): fire at this power while acquiring");
  acq->add_flag("--electric-dark", args->dark, "Subtract the optically masked pixels' mean (Ocean)");
  acq->add_flag("--nonlinearity", args->nonlinearity, "Apply the EEPROM nonlinearity correction (Ocean)");
  acq->callback([args, &run] { run = [args] { return run_acquire(*args); }; });
}

}  // namespace ramanbench::cli
