// Grain sizes: the truncated Gaussian's second moment, which sets the grain count for H.
#include "dem/size_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gouge::dem {
namespace {

TEST(SizeDistribution, MeanSquareDiameterIsTheTruncatedMoment) {
  // 4e5 draws; the tolerance is 4 standard errors of the sample mean of d^2 (~3e-4), far
  // below the untruncated moment's excess where the clip bites (1 + sigma^2 = 1.04 against
  // 1.0116 at width 1; at width 0.5 the clip sits at 2 sigma and the two differ by 0.002).
  for (double width : {0.5, 1.0, 3.0}) {
    SizeDistribution sizes;
    sizes.width = width;
    std::mt19937_64 rng(42);
    const auto d = draw_diameters(sizes, 400000, rng);
    double sum = 0.0, sum_sq = 0.0;
    for (double di : d) sum += di * di, sum_sq += di * di * di * di;
    const double n = static_cast<double>(d.size()), mean = sum / n;
    const double error = std::sqrt((sum_sq / n - mean * mean) / n);
    EXPECT_NEAR(mean_square_diameter(sizes), mean, 4.0 * error) << "width " << width;
    const double untruncated = 1.0 + std::pow(width * sizes.spread, 2);
    if (width >= 1.0) {
      EXPECT_GT(std::abs(untruncated - mean), 10.0 * error) << "width " << width;
    }
  }
  // The paper's default (clip at one sigma, s = 0.2): 1 + 0.04 (1 - 2 phi(1) / erf(1/sqrt 2)).
  SizeDistribution paper;
  EXPECT_NEAR(mean_square_diameter(paper), 1.011645, 1e-6);
  EXPECT_DOUBLE_EQ(mean_square_diameter(SizeDistribution{0.0, 1.0}), 1.0);
}

}  // namespace
}  // namespace gouge::dem
