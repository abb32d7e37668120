// The transient rule (MSER) and batch-mean errors on synthetic series with known answers.
#include "dem/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gouge::dem {
namespace {

TEST(SteadyState, MserCutsAnExponentialStartUp) {
  // 200 blocks: relaxation exp(-k/10) of amplitude 10 sigma on top of white noise.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  int good = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> z(200);
    for (std::size_t k = 0; k < z.size(); ++k)
      z[k] = 0.3 + 0.01 * noise(rng) + 0.1 * std::exp(-static_cast<double>(k) / 10.0);
    const std::size_t d = mser_truncation(z);
    // The bias exp(-d/10) * 0.1 falls below the noise 0.01 for d > 23; MSER stops near there.
    if (d >= 15 && d <= 60) ++good;
  }
  EXPECT_GE(good, 45);
}

TEST(SteadyState, MserKeepsAStationarySeries) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> z(200);
  for (auto& v : z) v = noise(rng);
  EXPECT_LT(mser_truncation(z), 40u);
}

TEST(SteadyState, BatchMeanErrorMatchesTheoryForWhiteNoise) {
  // Standard error of the mean of 16000 unit-variance samples is 1/sqrt(16000) = 0.0079.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> v(16000);
  for (auto& x : v) x = noise(rng);
  const MeanAndError r = batch_mean(v, 0, 16);
  EXPECT_NEAR(r.mean, 0.0, 4 * 0.0079);
  // 16 batches: the error estimate itself scatters by 1/sqrt(2*15) = 18%; allow 45%.
  EXPECT_NEAR(r.error, 0.0079, 0.45 * 0.0079);
  EXPECT_NEAR(standard_deviation(v, 0), 1.0, 0.02);
}

}  // namespace
}  // namespace gouge::dem
