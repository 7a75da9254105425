// The demo's laser simulator settings and its plan text.
#include "cli/demo_plan.hpp"

#include <fmt/core.h>

namespace ramanbench::cli {

instruments::LaserSimConfig demo_laser_config() {
  instruments::LaserSimConfig c;
  c.tune_min_nm = 320;
  c.tune_max_nm = 1100;
  c.wavelength_nm = 785;
  c.max_power_mw = 500;
  c.tune_rate_nm_per_s = 800;  // an OPO-like source; the RBL-1 default (10 nm/s) would take 80 s for the sweep
  c.warmup = std::chrono::milliseconds(300);
  c.watchdog_timeout = std::chrono::milliseconds(2000);
  return c;
}

namespace {

// The three simulated units of one film model, one per excitation range (TOML table array).
std::string spectrometer_units(std::string_view table, std::string_view sample) {
  struct Unit {
    const char* range_nm;
    const char* extra;
    int min_nm, max_nm;
  };
  constexpr Unit units[] = {
      {"326:362", "", 300, 400}, {"738:930", "", 700, 800}, {"1105:1400", "&detector=ingaas", 1000, 1100}};
  std::string out;
  for (const auto& u : units)
    out += fmt::format(
        "{}[[{}]]\nuri = \"sim:usb2000plus?sample={}&range_nm={}{}\"\nmin_excitation_nm = {}\nmax_excitation_nm = {}\n",
        out.empty() ? "" : "\n", table, sample, u.range_nm, u.extra, u.min_nm, u.max_nm);
  return out;
}

}  // namespace

std::string demo_plan_text(const std::string& laser_uri, const std::filesystem::path& calibration_result) {
  return fmt::format(R"(# The Rb-film excitation sweep of `ramanbench demo`: the paper's 325, 735 and 1100 nm and the
# calibration's lambda_opt. Rerun it while a laser simulator listens at the URI below:
#   ramanbench sim laser --modbus-tcp 127.0.0.1:PORT ...   then   ramanbench acquire --plan THIS --out DIR
[plan]
name = "demo-rb-sweep"
description = "Rb film (the paper's bands, and physics only) at 325, 735, 1100 nm and lambda_opt; three repeats each"

[instruments]
laser = "{laser}"

# One unit per excitation range, as on a real bench: Raman light from 325 nm excitation lies
# at 327-345 nm, from 735-780 nm at 745-900 nm, and from 1100 nm at 1124-1380 nm, where
# silicon is blind and an InGaAs array is needed.
{instrument_units}
[calibration]
# relative to this plan's folder
result = "{result}"

[acquisition]
integration_ms = 200
accumulations = 1
dark_frames = 2
throwaway_frames = 1
laser_warmup_ms = 300

[[sample]]
name = "rb-film"
excitation_nm = [325, 735, 1100, "calibrated"]
# Scattering grows as the fourth power of the frequency and the detectors differ, so each
# excitation gets the power that keeps its unit unsaturated; the report compares counts per
# mW and second.
power_mw = [0.5, 10, 150, 10]
repeats = 3

# The same film by physics alone (nu^4 scattering and the detectors' quantum efficiency; its
# two bands at every excitation, none of the paper's long-wavelength bands), on units of its own,
# so the report gives the paper's claim a verdict on both models.
[[sample]]
name = "rb-film-physics"
excitation_nm = [325, 735, 1100, "calibrated"]
power_mw = [0.5, 10, 150, 10]
repeats = 3

{physics_units}
[processing.despike]
threshold = 6

[processing.baseline]
method = "arpls"
lam = 1e5

[processing.crop]
min = 550
max = 1750

[processing.peaks]
prominence_rel = 0.04

# Every band fitted; a line the fit cannot take keeps its row with a fit_status saying why.
[processing.fit]
profile = "pseudo-voigt"

[output]
formats = ["csv", "jdx", "json", "png"]
)",
                     fmt::arg("laser", laser_uri), fmt::arg("result", calibration_result.string()),
                     fmt::arg("instrument_units", spectrometer_units("instruments.spectrometers", "rb-film")),
                     fmt::arg("physics_units", spectrometer_units("sample.spectrometers", "rb-film-physics")));
}

}  // namespace ramanbench::cli
