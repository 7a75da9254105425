// `ramanbench calibrate-camera --uri URI --out FILE.toml [--lines neon|argon|FILE.csv] [--frames N]`:
// fits a camera spectrometer's pixel -> nm polynomial from lamp frames (the URI's calibration
// gives the band and a rough axis; its stored dark is subtracted) and writes the calibration
// with the fitted coefficients. The fitted band can be written as a spectrum for inspection.
#include <fmt/core.h>

#include <memory>

#include "cli/commands.hpp"
#include "cli/paths.hpp"
#include "ramanbench/instruments/camera_spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/spectra/reference_standards.hpp"

namespace ramanbench::cli {
namespace {

struct CalibrateCameraArgs {
  std::string uri;
  std::string out;
  std::string lines = "neon";
  std::string spectrum_out;
  int frames = 8;
};

int run_calibrate_camera(const CalibrateCameraArgs& a) {
  if (a.frames < 1 || a.frames > 1000) return report_error("calibrate-camera", "--frames must be 1 ... 1000");
  std::filesystem::path lines_file = a.lines;
  if (a.lines == "neon" || a.lines == "argon")
    lines_file = assets_dir() / "calibration" / (a.lines + "_lines_nist.csv");
  auto lines = spectra::load_emission_lines(lines_file);
  if (!lines) return report_error("calibrate-camera", "--lines: " + lines.error().message);
  auto cam = instruments::open_camera_spectrometer(a.uri);
  if (!cam) return report_error("calibrate-camera", cam.error().message);
  std::vector<instruments::CameraImage> frames;
  for (int k = 0; k < a.frames; ++k) {
    auto f = (*cam)->grab_frame();
    if (!f) return report_error("calibrate-camera", f.error().message);
    frames.push_back(std::move(*f));
  }
  auto fit = instruments::calibrate_camera_wavelength(frames, (*cam)->calibration(), *lines, (*cam)->dark());
  if (!fit) return report_error("calibrate-camera", fit.error().message);
  const auto& w = fit->fit;
  if (auto r = write_file_atomic(a.out, instruments::format_camera_calibration(fit->updated)); !r)
    return report_error("calibrate-camera", r.error().message);
  if (!a.spectrum_out.empty()) {
    spectra::Spectrum s;
    s.y = fit->band;
    for (std::size_t i = 0; i < s.y.size(); ++i)
      s.x.push_back(spectra::evaluate_polynomial(fit->updated.wavelength_coeffs, static_cast<double>(i)));
    s.x_unit = spectra::XUnit::wavelength_nm;
    s.y_label = "counts";
    s.meta.title = "lamp band (" + a.lines + ")";
    s.meta.wavelength_coeffs = fit->updated.wavelength_coeffs;
    s.meta.processing.push_back(
        fmt::format("pixel -> nm fitted to {} lamp lines, RMS {:.4f} nm", w.lines_used, w.rms_nm));
    std::string ext = std::filesystem::path(a.spectrum_out).extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    const auto format = spectra::parse_file_format(ext).value_or(spectra::FileFormat::csv);
    if (auto r = spectra::write_spectrum(a.spectrum_out, s, format); !r)
      return report_error("calibrate-camera", r.error().message);
  }
  fmt::print(
      "{} lamp frames{}: {} peaks, {} lines fitted ({:.2f} - {:.2f} nm), order {}, RMS {:.4f} nm, "
      "leave-one-out RMS {:.4f} nm, start offset {:+.3f} nm\n",
      a.frames, (*cam)->has_dark() ? " minus the stored dark" : "", w.peaks_found, w.lines_used, w.min_line_nm,
      w.max_line_nm, w.order, w.rms_nm, w.cv_rms_nm, w.offset_nm);
  fmt::print("coefficients (nm, lambda = sum c_i px^i):");
  for (std::size_t i = 0; i < fit->updated.wavelength_coeffs.size(); ++i)
    fmt::print(" c{}={:.9g}", i, fit->updated.wavelength_coeffs[i]);
  fmt::print("\nwritten: {}\n", a.out);
  return 0;
}

}  // namespace

void add_calibrate_camera_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<CalibrateCameraArgs>();
  CLI::App* cmd = root.add_subcommand("calibrate-camera",
                                      "Fit a camera spectrometer's pixel -> nm axis from lamp frames "
                                      "and write the calibration file");
  cmd->add_option("--uri", args->uri,
                  "Camera looking at the lamp: camera://0?calibration=F, "
                  "camera-file://PATTERN?calibration=F or sim:camera?lamp=neon")
      ->required();
  cmd->add_option("--out", args->out, "Calibration file to write (TOML, atomically)")->required();
  cmd->add_option("--lines", args->lines,
                  "Lamp lines: neon, argon or a CSV (wavelength_nm_air,relative_intensity,source)");
  cmd->add_option("--frames", args->frames, "Lamp frames summed (default 8)");
  cmd->add_option("--spectrum", args->spectrum_out, "Also write the lamp band on the fitted axis (csv, jdx or json)");
  cmd->callback([args, &run] { run = [args] { return run_calibrate_camera(*args); }; });
}

}  // namespace ramanbench::cli
