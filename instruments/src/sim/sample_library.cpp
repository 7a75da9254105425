// Samples (ASTM E1840 polystyrene and cyclohexane, silicon 520.45 cm-1, the paper's Rb film)
// and the detector physics of the simulated spectrometers.
#include "ramanbench/instruments/sample_library.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::instruments {
namespace {

SampleModel polystyrene() {
  // ASTM E1840-96 positions; heights roughly as in a 785 nm polystyrene spectrum.
  return {"polystyrene",
          {{620.9, 0.25, 6},
           {795.8, 0.12, 8},
           {1001.4, 1.0, 5},
           {1031.8, 0.35, 6},
           {1155.3, 0.2, 8},
           {1450.5, 0.15, 12},
           {1583.1, 0.15, 8},
           {1602.3, 0.4, 8},
           {2852.4, 0.15, 14},
           {2904.5, 0.3, 18},
           {3054.3, 0.6, 12}},
          40,
          0.3};
}
SampleModel cyclohexane() {
  return {"cyclohexane",
          {{384.1, 0.1, 8},
           {426.3, 0.2, 8},
           {801.3, 1.0, 5},
           {1028.3, 0.45, 6},
           {1157.6, 0.15, 8},
           {1266.4, 0.25, 8},
           {1444.4, 0.4, 10},
           {2664.4, 0.08, 10},
           {2852.9, 0.9, 12},
           {2923.8, 0.8, 14},
           {2938.3, 0.9, 12}},
          30,
          0.05};
}
SampleModel silicon() {
  // First-order optical phonon (NMIJ CRM 5606-a value) and the weak second-order band.
  return {"silicon", {{520.45, 1.0, 4}, {950, 0.05, 40}}, 120, 0.02};
}
SampleModel rb_film() {
  // Bands of the Rb film in the seed paper: 1250 at every excitation, 1300 weakly from
  // ~735 nm up, and the broad 700 / 1450 and the shifted 1500 / 1600 modes only at long (paper: 1100 nm;
  // here >= 900 nm, so a silicon detector still sees them) excitation.
  return {"rb-film",
          {{1250, 1.0, 30},
           {1300, 0.3, 30, 700},
           {700, 0.6, 60, 900},
           {1450, 0.7, 60, 900},
           {1500, 0.5, 40, 900},
           {1600, 0.5, 40, 900}},
          15,
          0.6};
}

// The same film by physics alone: its two bands at every excitation, so any difference between
// excitations comes from the nu^4 scattering law and the detector's quantum efficiency, none
// from bands the paper reports at one wavelength.
SampleModel rb_film_physics() { return {"rb-film-physics", {{1250, 1.0, 30}, {1300, 0.3, 30}}, 15, 0.6}; }

}  // namespace

std::string describe_inputs(const SampleModel& m) {
  std::string out;
  for (const auto& b : m.bands) {
    if (!out.empty()) out += ", ";
    out += std::to_string(static_cast<int>(std::lround(b.shift_cm1)));
    out += b.min_excitation_nm > 0
               ? " cm-1 (from " + std::to_string(static_cast<int>(std::lround(b.min_excitation_nm))) + " nm only)"
               : " cm-1 (every excitation)";
  }
  return out;
}

std::optional<SampleModel> find_sample(std::string_view name) {
  if (name == "polystyrene" || name == "ps") return polystyrene();
  if (name == "cyclohexane") return cyclohexane();
  if (name == "silicon" || name == "si") return silicon();
  if (name == "rb-film" || name == "rb") return rb_film();
  if (name == "rb-film-physics") return rb_film_physics();
  if (name == "none" || name == "dark") return SampleModel{"none", {}, 0, 0};
  return std::nullopt;
}

std::vector<std::string> sample_names() {
  return {"polystyrene", "cyclohexane", "silicon", "rb-film", "rb-film-physics", "none"};
}

double silicon_qe(double nm) {
  if (nm < 200 || nm > 1100) return 0;
  // Broad maximum around 600 nm; falls towards the UV and, as silicon turns transparent,
  // steeply towards 1100 nm.
  const double blue = 1.0 / (1.0 + std::exp(-(nm - 330) / 30));
  const double red = 1.0 / (1.0 + std::exp((nm - 960) / 45));
  return 0.85 * blue * red;
}

double ingaas_qe(double nm) {
  if (nm < 800 || nm > 1800) return 0;
  const double blue = 1.0 / (1.0 + std::exp(-(nm - 920) / 15));
  const double red = 1.0 / (1.0 + std::exp((nm - 1650) / 20));
  return 0.8 * blue * red;
}

double detector_qe(DetectorMaterial material, double nm) {
  return material == DetectorMaterial::ingaas ? ingaas_qe(nm) : silicon_qe(nm);
}

DetectorModel ingaas_detector() {
  DetectorModel d;
  d.material = DetectorMaterial::ingaas;
  d.bias_counts = 1500;
  d.dark_counts_per_ms = 6;  // TEC-cooled to about -15 degC, still far above silicon
  d.read_noise_counts = 18;
  d.gain_counts_per_electron = 0.4;
  return d;
}

std::vector<double> expected_signal_e_per_ms(const SampleModel& sample, const LaserIllumination& laser,
                                             std::span<const double> wavelengths_nm, DetectorMaterial material) {
  std::vector<double> out(wavelengths_nm.size(), 0.0);
  if (!laser.emitting || laser.power_mw <= 0 || laser.wavelength_nm <= 0) return out;
  const double ex = laser.wavelength_nm;
  const double nu_ex = 1e7 / ex;
  // Fluorescence is stronger at short excitation (more absorbing electronic states reached).
  const double fluor_scale = sample.fluorescence_strength * sample.raman_strength * std::exp(-(ex - 532) / 180);
  const double fluor_centre = ex + 90;
  for (std::size_t i = 0; i < wavelengths_nm.size(); ++i) {
    const double nm = wavelengths_nm[i];
    if (nm <= ex) continue;  // the edge filter blocks the laser and anti-Stokes side
    const double nu_s = 1e7 / nm;
    const double shift = nu_ex - nu_s;
    double raman = 0;
    for (const auto& b : sample.bands) {
      if (ex < b.min_excitation_nm) continue;
      const double hw = b.fwhm_cm1 / 2;
      const double d = shift - b.shift_cm1;
      raman += b.relative_height * hw * hw / (d * d + hw * hw);
    }
    // Scattering goes with the fourth power of the scattered frequency; normalised at 785 nm
    // excitation, 1000 cm-1 shift, so raman_strength keeps its meaning.
    const double nu_ref = 1e7 / 785.0 - 1000.0;
    raman *= sample.raman_strength * std::pow(nu_s / nu_ref, 4);
    const double fz = (nm - fluor_centre) / 120;
    const double fluor = fluor_scale * std::exp(-fz * fz);
    out[i] = (raman + fluor) * laser.power_mw * detector_qe(material, nm);
  }
  return out;
}

namespace {

// Standard-normal deviates from a fixed table picked by a fast generator: frames are rendered
// thousands of times a second, and std::normal_distribution per pixel dominated the cost.
class FastNormal {
 public:
  explicit FastNormal(std::mt19937_64& rng) : state_(rng() | 1) {}
  double operator()() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return table()[state_ & (k_size - 1)];
  }

 private:
  static constexpr std::size_t k_size = 1 << 16;
  static const std::vector<double>& table() {
    static const std::vector<double> t = [] {
      std::vector<double> v(k_size);
      std::mt19937_64 g(12345);
      std::normal_distribution<double> n(0.0, 1.0);
      for (auto& x : v) x = n(g);
      return v;
    }();
    return t;
  }
  std::uint64_t state_;
};

}  // namespace

void render_exposure(std::span<const double> signal, const DetectorModel& det, const ExposureParams& p,
                     std::mt19937_64& rng, std::span<std::uint16_t> out) {
  FastNormal unit(rng);
  const double dark_e = det.dark_counts_per_ms / det.gain_counts_per_electron * p.integration_ms *
                        std::exp2((p.temperature_c - 25) / det.dark_doubling_c);
  const double clamp = std::min(p.clamp_max, det.max_count);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool masked = p.masked && i >= p.masked->first && i <= p.masked->second;
    const double light_e = masked || i >= signal.size() ? 0.0 : signal[i] * p.integration_ms;
    const double electrons = light_e + dark_e;
    // Shot noise (Poisson, Gaussian limit) on light and dark electrons, then read noise.
    const double e_noisy = std::max(0.0, electrons + std::sqrt(electrons) * unit());
    double counts = det.bias_counts + e_noisy * det.gain_counts_per_electron + det.read_noise_counts * unit();
    out[i] = static_cast<std::uint16_t>(std::clamp(std::round(counts), 0.0, clamp));
  }
  // Cosmic rays: Poisson number of 1-2 pixel spikes per exposure.
  std::poisson_distribution<int> spikes(det.cosmic_rate_per_s * p.integration_ms / 1000.0);
  const int n = spikes(rng);
  std::uniform_int_distribution<std::size_t> where(0, out.empty() ? 0 : out.size() - 1);
  std::uniform_real_distribution<double> height(2000, 20000);
  for (int k = 0; k < n && !out.empty(); ++k) {
    const auto i = where(rng);
    const double h = height(rng);
    out[i] = static_cast<std::uint16_t>(std::min(clamp, out[i] + h));
    if (i + 1 < out.size()) out[i + 1] = static_cast<std::uint16_t>(std::min(clamp, out[i + 1] + h / 3));
  }
}

}  // namespace ramanbench::instruments
