// The transient rule (MSER), the autocorrelation-time errors and the steady-state verdict on
// synthetic series with known answers.
#include "dem/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gouge::dem {
namespace {

/// AR(1), x_k = phi x_{k-1} + e_k with unit-variance innovations, started in its stationary
/// distribution. Its integrated autocorrelation time is (1 + phi) / (2 (1 - phi)) samples and the
/// standard error of the mean of n values sqrt(2 tau var / n), var = 1 / (1 - phi^2).
std::vector<double> ar1(std::size_t n, double phi, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> x(n);
  x[0] = gauss(rng) / std::sqrt(1.0 - phi * phi);
  for (std::size_t k = 1; k < n; ++k) x[k] = phi * x[k - 1] + gauss(rng);
  return x;
}

double ar1_tau(double phi) { return (1.0 + phi) / (2.0 * (1.0 - phi)); }
double ar1_error(std::size_t n, double phi) {
  return std::sqrt(2.0 * ar1_tau(phi) / (1.0 - phi * phi) / static_cast<double>(n));
}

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

TEST(TimeSeries, ErrorOfCorrelatedSeriesMatchesTheAutocorrelationTime) {
  // Averaged over 100 realisations, the estimated error must be within 10% of the exact one.
  // One estimate scatters by ~sqrt(2 (2W+1) / n) / 2 in relative terms (W ~ 5 tau): 4% for
  // phi = 0.9, n = 20000 and 20% for phi = 0.98, n = 2000 (~20 independent samples), so the
  // mean of 100 scatters by 0.4-2%, and 10% also bounds the estimator's residual bias (measured
  // +0.1% to +3.3% over these cases). 16 batch means, the rule this replaced, underrate the
  // same cases by -1%, 5%, 7% and 22% (measured the same way): the last one fails this test.
  for (const auto& [phi, n] : {std::pair{0.9, std::size_t{20000}}, std::pair{0.98, std::size_t{20000}},
                               std::pair{0.95, std::size_t{4000}}, std::pair{0.98, std::size_t{2000}}}) {
    std::mt19937_64 rng(11);
    double sum_error = 0.0, sum_tau = 0.0, sum_independent = 0.0;
    for (int realisation = 0; realisation < 100; ++realisation) {
      const SeriesStatistic s = series_statistic(ar1(n, phi, rng));
      sum_error += s.error;
      sum_tau += s.autocorrelation_time;
      sum_independent += s.independent_samples;
    }
    SCOPED_TRACE("phi = " + std::to_string(phi) + ", n = " + std::to_string(n));
    EXPECT_NEAR(sum_error / 100 / ar1_error(n, phi), 1.0, 0.10);
    EXPECT_NEAR(sum_tau / 100 / ar1_tau(phi), 1.0, 0.20);  // tau ~ error^2: twice the error's band
    EXPECT_NEAR(sum_independent / 100, static_cast<double>(n) / (2 * ar1_tau(phi)),
                0.2 * static_cast<double>(n) / (2 * ar1_tau(phi)));
  }
}

TEST(TimeSeries, WhiteNoiseHasTauOneHalfAndAConstantHasNoError) {
  std::mt19937_64 rng(3);
  const SeriesStatistic s = series_statistic(ar1(10000, 0.0, rng));
  // White noise: rho(t) ~ N(0, 1/n), the window stops within a few lags: tau = 0.5 +- 0.05.
  EXPECT_NEAR(s.autocorrelation_time, 0.5, 0.05);
  EXPECT_NEAR(s.error, 0.01, 0.001);  // 1 / sqrt(10000), +-10%
  const SeriesStatistic c = series_statistic(std::vector<double>(50, 2.5));
  EXPECT_EQ(c.mean, 2.5);
  EXPECT_EQ(c.error, 0.0);
  // The range: the first 10 of 20 values (1..10) have mean 5.5.
  std::vector<double> ramp(20);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = static_cast<double>(k + 1);
  EXPECT_DOUBLE_EQ(series_statistic(ramp, 0, 10).mean, 5.5);
  EXPECT_DOUBLE_EQ(series_statistic(ramp, 10).mean, 15.5);
}

TEST(SteadyVerdict, ASeriesWithAKnownDriftIsTransient) {
  // AR(1) (tau = 9.5 samples) of 4000 samples plus a drift of 0.0015 sigma_x per sample: the
  // halves' means differ by 3 sigma_x, their errors are sqrt(2 tau / 2000) sigma_x = 0.097
  // sigma_x each, so z ~ 22; the test asks for > 5. The verdict must name the quantity.
  std::mt19937_64 rng(5);
  std::vector<double> porosity = ar1(4000, 0.9, rng), friction = ar1(4000, 0.9, rng);
  const double sigma_x = 1.0 / std::sqrt(1.0 - 0.81);
  for (std::size_t k = 0; k < porosity.size(); ++k) porosity[k] += 0.0015 * sigma_x * static_cast<double>(k);
  const SteadyJudgement j =
      judge_steady({{"friction_boundary", friction}, {"porosity", porosity}}, 0, series_end, SteadyCriteria{});
  EXPECT_FALSE(j.steady);
  EXPECT_NE(j.reason.find("porosity drifts"), std::string::npos) << j.reason;
  ASSERT_EQ(j.quantities.size(), 2u);
  EXPECT_FALSE(j.quantities[0].drifts);
  EXPECT_TRUE(j.quantities[1].drifts);
  EXPECT_GT(j.quantities[1].drift.z, 5.0);
}

TEST(SteadyVerdict, StationarySeriesAreSteadyAndRarelyFlagged) {
  // 300 stationary AR(1) realisations of 4000 samples (tau = 9.5): at |z| <= 3 a normal z would
  // flag 0.3%; the detrended errors and the estimated tau fatten the tails somewhat. More than
  // 3% flagged (9 of 300) would make the verdict useless on steady runs.
  std::mt19937_64 rng(6);
  int flagged = 0;
  for (int r = 0; r < 300; ++r)
    flagged += !judge_steady({{"porosity", ar1(4000, 0.9, rng)}}, 0, series_end, SteadyCriteria{}).steady;
  EXPECT_LE(flagged, 9);
}

TEST(SteadyVerdict, TooFewIndependentSamplesIsTransient) {
  // 400 samples at tau = 49.5: about 4 independent samples, fewer than the 20 required.
  std::mt19937_64 rng(7);
  const SteadyJudgement j = judge_steady({{"inertial_number", ar1(400, 0.98, rng)}}, 0, series_end, SteadyCriteria{});
  EXPECT_FALSE(j.steady);
  EXPECT_NE(j.reason.find("inertial_number has"), std::string::npos) << j.reason;
  EXPECT_NE(j.reason.find("independent samples"), std::string::npos) << j.reason;
  EXPECT_LT(j.quantities[0].statistic.independent_samples, 20.0);
}

TEST(SteadyVerdict, OnlyTheKeptPartIsJudged) {
  // A start-up ramp in the first 1000 samples, then stationary noise: judged from sample 1000 on
  // the run is steady; judged whole it drifts.
  std::mt19937_64 rng(8);
  std::vector<double> v = ar1(5000, 0.5, rng);
  for (std::size_t k = 0; k < 1000; ++k) v[k] += 10.0 * (1.0 - static_cast<double>(k) / 1000.0);
  EXPECT_TRUE(judge_steady({{"friction_boundary", v}}, 1000, series_end, SteadyCriteria{}).steady);
  EXPECT_FALSE(judge_steady({{"friction_boundary", v}}, 0, series_end, SteadyCriteria{}).steady);
}

}  // namespace
}  // namespace gouge::dem
