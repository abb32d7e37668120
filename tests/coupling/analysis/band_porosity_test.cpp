// Porosity inside / outside fast zones across runs: phi_c - phi_qs, I_c (Eq. 11) and the control.
#include "coupling/analysis/band_porosity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace gouge::fit {
namespace {

struct Runs {
  std::vector<double> inertial, inside, outside;
};

/// Six runs below I = 1e-3 with the given in/out difference, six above with another, each
/// difference with Gaussian run-to-run scatter of 3e-4 (the paper's +-0.001 over its runs).
Runs synthetic(double below, double above, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> scatter(0.0, 3e-4);
  Runs r;
  for (int k = 0; k < 12; ++k) {
    const bool low = k < 6;
    const double I = low ? 1e-4 * (k + 1) : 1e-2 * (k - 5);
    const double outside = 0.1858 + 0.224 * std::pow(I, 0.85);
    r.inertial.push_back(I);
    r.outside.push_back(outside);
    r.inside.push_back(outside + (low ? below : above) + scatter(rng));
  }
  return r;
}

TEST(BandPorosity, RecoversThePapersCriticalInertialNumberFromABandSignature) {
  const continuum::DilatancyLaw paper;  // Eq. 8
  const Runs r = synthetic(3.2e-3, 0.0, 3);
  const BandPorosity b = band_porosity(r.inertial, r.inside, r.outside, {}, 1e-3, paper);
  EXPECT_EQ(b.runs_below, 6u);
  EXPECT_EQ(b.runs_above, 6u);
  // Standard error 3e-4 / sqrt(6) = 1.2e-4 on the excess: 3 SE = 3.7e-4.
  EXPECT_NEAR(b.excess, 3.2e-3, 3.7e-4);
  EXPECT_NEAR(b.excess_err, 1.2e-4, 0.6e-4);
  // Eq. 11 with the paper's 3.2e-3: I_c = 6.75e-3; 3 SE of the excess move it by ~14%.
  EXPECT_NEAR(b.critical_inertial_number, 6.75e-3, 0.14 * 6.75e-3);
  EXPECT_LT(b.critical_inertial_ci.low, b.critical_inertial_number);
  EXPECT_GT(b.critical_inertial_ci.high, b.critical_inertial_number);
  EXPECT_TRUE(b.band_signature);
}

TEST(BandPorosity, TheSameDifferenceInDistributedRunsIsNoBandSignature) {
  const Runs r = synthetic(3.5e-3, 3.5e-3, 5);
  const BandPorosity b = band_porosity(r.inertial, r.inside, r.outside, {}, 1e-3, continuum::DilatancyLaw{});
  EXPECT_NEAR(b.control, 3.5e-3, 3.7e-4);
  EXPECT_FALSE(b.band_signature);
  // Without runs below the limit there is no estimate at all.
  const BandPorosity none = band_porosity(r.inertial, r.inside, r.outside, {}, 1e-5, continuum::DilatancyLaw{});
  EXPECT_EQ(none.runs_below, 0u);
  EXPECT_EQ(none.critical_inertial_number, 0.0);
  EXPECT_FALSE(none.band_signature);
}

}  // namespace
}  // namespace gouge::fit
