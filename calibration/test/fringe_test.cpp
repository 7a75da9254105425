// The path-sum fringe against the vectors of docs/calibration.md, "Finite pulses and the path sum", the Rabi formula and
// the resonance contrast formula; the butterfly's ideal limit.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/fringe.hpp"

using namespace ramanbench::calibration;

namespace {
FringeShape<double> mz(double t1, double t2, double t3, double d) {
  static const PathStructure ps = make_path_structure(make_sequence(Geometry::mach_zehnder));
  return fringe_shape<double>(ps, {t1, t2, t3, 0}, {d, d, d, 0});
}
}  // namespace

TEST(Fringe, MachZehnderVectors) {
  struct V {
    double t1, t2, t3, d, half_c, p0;
  };
  const V vectors[] = {{k_pi / 2, k_pi, k_pi / 2, 0, 0.50000, 0.50000},
                       {1.30, 2.90, 1.50, 0, 0.47359, 0.50919},
                       {1.00, 3.30, 1.20, 0, 0.38969, 0.59667},
                       {k_pi / 2, k_pi, k_pi / 2, 0.6, 0.48155, 0.50044}};
  for (const auto& v : vectors) {
    const auto f = mz(v.t1, v.t2, v.t3, v.d);
    EXPECT_NEAR(half_contrast(f), v.half_c, 5e-6) << v.t1 << " " << v.t2 << " " << v.t3 << " d=" << v.d;
    EXPECT_NEAR(f.offset, v.p0, 5e-6);
    // Symmetric MZ: equal detuning on every pulse leaves the fringe phase alone.
    EXPECT_NEAR(fringe_phase_rad(f), 0.0, 1e-12);
  }
}

TEST(Fringe, ProbabilityConvention) {
  const auto f = mz(k_pi / 2, k_pi, k_pi / 2, 0);
  // P = P0 - (C/2) cos(dphi): dark at dphi = 0, bright at pi, mid-fringe at pi/2.
  EXPECT_NEAR(fringe_probability(f, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(fringe_probability(f, k_pi), 1.0, 1e-15);
  EXPECT_NEAR(fringe_probability(f, k_pi / 2), 0.5, 1e-15);
}

TEST(Fringe, ResonanceContrastFormula) {
  for (double t1 : {0.9, 1.4, 1.7})
    for (double t2 : {2.6, 3.0, 3.5})
      for (double t3 : {1.1, 1.57}) {
        const double c = std::sin(t1) * std::sin(t3) * std::pow(std::sin(t2 / 2), 2);
        EXPECT_NEAR(2 * half_contrast(mz(t1, t2, t3, 0)), c, 1e-12);
      }
}

TEST(Fringe, RabiFormulaOfOnePiPulse) {
  const double expect[] = {1.00000, 0.96061, 0.77281};
  const double ratio[] = {0.0, 0.2, 0.5};
  for (int i = 0; i < 3; ++i) {
    const auto a = pulse_amplitudes(k_pi, ratio[i] * k_pi);
    const double transfer = a.kick.re * a.kick.re + a.kick.im * a.kick.im;
    EXPECT_NEAR(transfer, expect[i], 5e-6);
    EXPECT_NEAR(transfer + a.stay.re * a.stay.re + a.stay.im * a.stay.im, 1.0, 1e-14);  // unitary
  }
}

TEST(Fringe, ButterflyIdealLimitAndPathCount) {
  const PathStructure ps = make_path_structure(make_sequence(Geometry::butterfly));
  EXPECT_EQ(ps.path_count, 8u);    // half of the 16 paths end in |2>
  EXPECT_EQ(ps.fringe_count, 1u);  // exactly one closed pair carries the sequence phase
  const auto f = fringe_shape<double>(ps, {k_pi / 2, k_pi, k_pi, k_pi / 2}, {0, 0, 0, 0});
  EXPECT_NEAR(half_contrast(f), 0.5, 1e-12);
  EXPECT_NEAR(f.offset, 0.5, 1e-12);
  EXPECT_NEAR(fringe_phase_rad(f), 0.0, 1e-12);
  // Imperfect pulses lose contrast and the probability stays a probability at every phase.
  const auto g = fringe_shape<double>(ps, {1.4, 3.0, 3.2, 1.5}, {0.1, 0.2, 0.2, 0.1});
  EXPECT_LT(half_contrast(g), 0.5);
  EXPECT_GT(half_contrast(g), 0.45);
  for (double phi = 0; phi < 2 * k_pi; phi += 0.1) {
    const double p = fringe_probability(g, phi);
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
  }
}

TEST(Fringe, MachZehnderPathsMatchTheFourListed) {
  const PathStructure ps = make_path_structure(make_sequence(Geometry::mach_zehnder));
  EXPECT_EQ(ps.path_count, 4u);
  EXPECT_EQ(ps.fringe_count, 1u);
  EXPECT_EQ(ps.constant_count, 0u);
}
