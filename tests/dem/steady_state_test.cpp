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

TEST(SteadyState, BatchMeanErrorIsTheStandardErrorOfTheBatchMeans) {
  // By hand: 1..8 in 4 batches has batch means 1.5, 3.5, 5.5, 7.5, their variance 20/3, and
  // the error sqrt(20/3 / 4) = 1.2909944487358056.
  const MeanAndError exact = batch_mean({1, 2, 3, 4, 5, 6, 7, 8}, 0, 4);
  EXPECT_DOUBLE_EQ(exact.mean, 4.5);
  EXPECT_NEAR(exact.error, 1.2909944487358056, 1e-15);
  EXPECT_EQ(exact.batches, 4u);
  // The first samples are skipped: 3..8 in 3 batches, means 3.5, 5.5, 7.5, error sqrt(4/3).
  EXPECT_NEAR(batch_mean({1, 2, 3, 4, 5, 6, 7, 8}, 2, 3).error, std::sqrt(4.0 / 3.0), 1e-15);
}

TEST(SteadyState, BatchMeanErrorMatchesTheoryForWhiteNoise) {
  // Standard error of the mean of 16000 unit-variance samples: 1/sqrt(16000) = 0.0079. One
  // 16-batch estimate scatters by 1/sqrt(2*15) = 18%; the mean of 200 independent estimates
  // scatters by 18%/sqrt(200) = 1.3%, so 5% is 4 of its standard deviations.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> v(16000);
  double sum_error = 0.0;
  for (int realisation = 0; realisation < 200; ++realisation) {
    for (auto& x : v) x = noise(rng);
    sum_error += batch_mean(v, 0, 16).error;
  }
  EXPECT_NEAR(sum_error / 200 / (1.0 / std::sqrt(16000.0)), 1.0, 0.05);
  const MeanAndError r = batch_mean(v, 0, 16);
  EXPECT_NEAR(r.mean, 0.0, 4 * 0.0079);
  EXPECT_NEAR(standard_deviation(v, 0), 1.0, 0.02);
}

}  // namespace
}  // namespace gouge::dem
