// Test-data generator for the camera command-line tests: renders simulated frames into DIR —
// polystyrene raman_%03d.png, dark_%03d.png (laser off), neon_%03d.png (lamp) — and writes
// camera.toml (the true calibration, with the dark frames) and camera-rough.toml (the axis
// 1.1 nm and 0.3 % off, what calibrate-camera starts from).
//   ramanbench-camera-frames DIR [N]
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "camera/camera_sim.hpp"
#include "ramanbench/base/assets.hpp"
#include "ramanbench/base/atomic_file.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ramanbench-camera-frames DIR [N]\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const int n = argc > 2 ? std::atoi(argv[2]) : 4;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  bool on = true;
  SimCameraScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = [&on] { return LaserIllumination{on, 100, 785}; };
  SimCameraSource src(SimCameraOptics{}, scene, 5);
  auto lines = spectra::load_emission_lines(base::assets_dir() / "calibration/neon_lines_nist.csv");
  if (!lines) {
    std::fprintf(stderr, "%s\n", lines.error().message.c_str());
    return 1;
  }
  const auto write = [&](const char* stem, int k) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%03d.png", stem, k);
    if (auto r = write_camera_image(dir / name, src.render(20.0)); !r) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      std::exit(1);
    }
  };
  for (int k = 0; k < n; ++k) write("raman", k);
  on = false;
  for (int k = 0; k < n; ++k) write("dark", k);
  src.scene().lamp = *lines;
  src.scene().lamp_counts_per_ms = 11;
  for (int k = 0; k < n; ++k) write("neon", k);
  on = true;
  auto cal = src.matching_calibration(25);
  cal.exposure_us = 20000;
  cal.excitation_nm = 785;
  cal.dark_frames = "dark_%03d.png";
  cal.dark_frame_count = n;
  auto rough = cal;
  rough.wavelength_coeffs[0] += 1.1;
  rough.wavelength_coeffs[1] *= 1.003;
  if (!write_file_atomic(dir / "camera.toml", format_camera_calibration(cal)) ||
      !write_file_atomic(dir / "camera-rough.toml", format_camera_calibration(rough))) {
    std::fprintf(stderr, "cannot write the calibration files in %s\n", dir.c_str());
    return 1;
  }
  std::printf("%d frames each of raman, dark, neon and two calibrations in %s\n", n, dir.c_str());
  return 0;
}
