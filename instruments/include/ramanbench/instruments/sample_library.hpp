// Samples for the simulated spectrometers and the physics that turns a sample, a laser and
// a detector into counts: Raman bands (x laser power x scattered-frequency^4), a detector QE
// curve, an excitation-dependent fluorescence background, dark current growing with
// integration time and temperature, shot and read noise, cosmic rays and saturation.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::instruments {

struct RamanBand {
  double shift_cm1 = 0;
  double relative_height = 1;
  double fwhm_cm1 = 8;
  double min_excitation_nm = 0;  // the band only appears at longer excitation (the Rb film)
};

struct SampleModel {
  std::string name;
  std::vector<RamanBand> bands;
  double raman_strength = 1;         // counts per ms per mW at the tallest band, 785 nm, QE 1
  double fluorescence_strength = 0;  // relative to raman_strength, at 532 nm excitation
};

// polystyrene, cyclohexane, silicon, rb-film (also "rb"; the paper's bands, some only at long
// excitation), rb-film-physics (its two bands everywhere: nu^4 and detector QE only), none.
std::optional<SampleModel> find_sample(std::string_view name);
// The model's bands as a report states them: "1250 cm-1 (every excitation), 700 cm-1 (from 900 nm only)".
std::string describe_inputs(const SampleModel& m);
std::vector<std::string> sample_names();

// Silicon CCDs see 200-1100 nm; InGaAs arrays (NIRQuest-class units behind 1064 nm lasers)
// 900-1700 nm, with more dark current and read noise.
enum class DetectorMaterial { silicon, ingaas };

struct DetectorModel {
  DetectorMaterial material = DetectorMaterial::silicon;
  double bias_counts = 1000;        // electronic offset
  double dark_counts_per_ms = 0.8;  // at 25 degC
  double dark_doubling_c = 6.5;     // dark current doubles every this many degC
  double read_noise_counts = 6;
  double gain_counts_per_electron = 0.5;
  double max_count = 65535;        // ADC full scale (saturation)
  double cosmic_rate_per_s = 0.3;  // spikes per second of exposure
};

// Silicon detector quantum efficiency, 0..1, broad maximum near 600 nm, gone past 1100 nm.
double silicon_qe(double wavelength_nm);
// InGaAs quantum efficiency, 0..1, flat near 0.8 from about 950 to 1600 nm.
double ingaas_qe(double wavelength_nm);
double detector_qe(DetectorMaterial material, double wavelength_nm);
// The detector model of a cooled InGaAs array (dark current, read noise, gain).
DetectorModel ingaas_detector();

// Renders the expected (noise-free) photo-electrons per ms for each wavelength.
std::vector<double> expected_signal_e_per_ms(const SampleModel& sample, const LaserIllumination& laser,
                                             std::span<const double> wavelengths_nm,
                                             DetectorMaterial material = DetectorMaterial::silicon);

// One raw exposure: signal x time, dark, noise, spikes, saturation. Pixels in `masked`
// ([first, last], optically dark) see no light.
struct ExposureParams {
  double integration_ms = 1;
  double temperature_c = 25;
  std::optional<std::pair<std::size_t, std::size_t>> masked;
  double clamp_max = 65535;
};
void render_exposure(std::span<const double> signal_e_per_ms, const DetectorModel& det, const ExposureParams& p,
                     std::mt19937_64& rng, std::span<std::uint16_t> out);

}  // namespace ramanbench::instruments
