// Simulated spectrometers configured by URI: the grating range (range_nm) reaches the driver
// through the EEPROM coefficients, and an InGaAs detector sees the Raman light of 1100 nm
// excitation that a silicon one cannot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ramanbench/instruments/sample_library.hpp"
#include "ramanbench/instruments/spectrometer.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;

namespace {

SpectrometerOpenOptions lit(double nm, double mw) {
  SpectrometerOpenOptions o;
  o.virtual_time = true;
  o.laser = [nm, mw] { return LaserIllumination{true, mw, nm}; };
  return o;
}

// Mean counts within +-3 nm of `nm` minus the mean over the whole frame's lowest decile.
double band_excess(const Spectrometer& s, const SpectrumFrame& f, double nm) {
  const auto wl = s.wavelengths_nm();
  double in = 0;
  int n = 0;
  for (std::size_t i = 0; i < wl.size(); ++i)
    if (std::abs(wl[i] - nm) <= 3) {
      in += f.counts[i];
      ++n;
    }
  std::vector<double> sorted = f.counts;
  std::sort(sorted.begin(), sorted.end());
  double floor = 0;
  const std::size_t k = sorted.size() / 10;
  for (std::size_t i = 0; i < k; ++i) floor += sorted[i];
  return in / std::max(n, 1) - floor / static_cast<double>(std::max<std::size_t>(k, 1));
}

}  // namespace

TEST(SimDetector, RangeReachesTheDriverThroughTheEeprom) {
  auto s = open_spectrometer("sim:usb2000plus?sample=rb-film&range_nm=330:400", lit(325, 20));
  ASSERT_TRUE(s) << s.error().message;
  const auto& c = (*s)->wavelength_coeffs();
  ASSERT_GE(c.size(), 2u);
  EXPECT_NEAR(c[0], 330, 1e-6);
  EXPECT_NEAR(c[0] + c[1] * 2047, 400, 1e-3);
  auto f = (*s)->acquire();
  ASSERT_TRUE(f) << f.error().message;
  // Rb film 1250 cm-1 under 325 nm excitation: 1e7 / (1e7/325 - 1250) = 338.75 nm.
  EXPECT_GT(band_excess(**s, *f, 338.75), 50);
}

TEST(SimDetector, InGaAsSeesRamanOf1100nmExcitationSiliconDoesNot) {
  const double band_nm = 1e7 / (1e7 / 1100.0 - 1250);  // 1275.4 nm
  auto ingaas = open_spectrometer("sim:usb2000plus?sample=rb-film&range_nm=1120:1400&detector=ingaas", lit(1100, 200));
  auto silicon = open_spectrometer("sim:usb2000plus?sample=rb-film&range_nm=1120:1400", lit(1100, 200));
  ASSERT_TRUE(ingaas && silicon);
  ASSERT_TRUE((*ingaas)->set_integration(std::chrono::milliseconds(500)));
  ASSERT_TRUE((*silicon)->set_integration(std::chrono::milliseconds(500)));
  auto fi = (*ingaas)->acquire();
  auto fs = (*silicon)->acquire();
  ASSERT_TRUE(fi && fs);
  EXPECT_GT(band_excess(**ingaas, *fi, band_nm), 100);
  EXPECT_LT(band_excess(**silicon, *fs, band_nm), 30);  // silicon is transparent there: dark and noise only
}

TEST(SimDetector, QuantumEfficiencyCurves) {
  EXPECT_GT(silicon_qe(600), 0.7);
  EXPECT_EQ(silicon_qe(1200), 0);
  EXPECT_GT(ingaas_qe(1300), 0.75);
  EXPECT_LT(ingaas_qe(850), 0.05);
  EXPECT_EQ(detector_qe(DetectorMaterial::ingaas, 1300), ingaas_qe(1300));
}

TEST(SimDetector, BadParametersNameThemselves) {
  SpectrometerOpenOptions o;
  o.virtual_time = true;
  auto a = open_spectrometer("sim:usb2000plus?range_nm=400:330", o);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("range_nm must be LO:HI"), std::string::npos) << a.error().message;
  auto b = open_spectrometer("sim:usb2000plus?detector=germanium", o);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("detector 'germanium'"), std::string::npos);
  auto c = open_spectrometer("sim:wasatch-785?range_nm=800:900", o);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("Ocean"), std::string::npos);
}
