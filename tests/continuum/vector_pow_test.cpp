// pow over a profile (continuum/vector_pow.hpp) against std::pow, and Eq. 8's porosity profile
// against the scalar law.
#include "continuum/vector_pow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "continuum/laws.hpp"

namespace gouge::continuum {
namespace {

/// The vector path's bound against std::pow, relative: exp2 and log2 within a few ulp each, and
/// the rounding of y = p log2 x (half an ulp of y, absolute) becomes a relative error of y's ulp
/// x ln 2 in 2^y: (4 + |y|) x 2.3e-16 covers both with room (the largest measured, 5.5e-15 at
/// p = 1/0.81, x = 2.6e-14, is 0.4 of it). 1 ulp where std::pow is taken.
double pow_tolerance(double x, double p) {
  const double y = x > 0 ? std::abs(p * std::log2(x)) : 0.0;
  return vector_pow_available() ? (4.0 + y) * 2.3e-16 : 2.3e-16;
}

TEST(VectorPow, WithinItsBoundOfStdPow) {
  // I from 1e-14 to 1 (every inertial number a profile holds, 0 included) and the exponents
  // of Eq. 5 and 8. Lengths 0..19 exercise the masked tail.
  std::vector<double> x;
  for (int k = 0; k <= 1400; ++k) x.push_back(std::pow(10.0, -14.0 + 0.01 * k));
  x.push_back(0.0);
  if (vector_pow_available()) std::printf("vector path: libmvec AVX-512 exp2 and log2\n");
  for (double p : {0.81, 0.85, 1.0 / 0.81, 0.5, 2.0}) {
    std::vector<double> out(x.size());
    pow_each(x.data(), p, out.data(), x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double want = std::pow(x[k], p);
      EXPECT_LE(std::abs(out[k] - want), pow_tolerance(x[k], p) * want) << "x = " << x[k] << ", p = " << p;
    }
  }
  for (std::size_t n = 0; n < 20; ++n) {
    std::vector<double> in(x.begin(), x.begin() + static_cast<long>(n)), out(n + 1, -7.0);
    pow_each(in.data(), 0.85, out.data(), n);
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_LE(std::abs(out[k] - std::pow(in[k], 0.85)), pow_tolerance(in[k], 0.85) * out[k]);
    EXPECT_EQ(out[n], -7.0) << "wrote past n = " << n;
  }
}

TEST(VectorPow, EdgeValuesAsStdPow) {
  // 0, 1 and inf exactly as std::pow, NaN stays NaN, and p = 0 gives 1 everywhere (0^0 = 1).
  const std::vector<double> x = {0.0, 1.0, INFINITY, NAN, 0.25, 0.0, 1.0, 2.0, 0.5};
  for (double p : {0.85, 2.0, 0.0}) {
    std::vector<double> out(x.size());
    pow_each(x.data(), p, out.data(), x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double want = std::pow(x[k], p);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(out[k])) << k;
      } else if (x[k] == 0.0 || x[k] == 1.0 || std::isinf(x[k]) || p == 0.0) {
        EXPECT_EQ(out[k], want) << "x = " << x[k] << ", p = " << p;
      }
    }
  }
}

TEST(VectorPow, PorosityProfileIsEq8) {
  const DilatancyLaw law;
  std::vector<double> inertial = {0.0, 1e-6, 3e-4, 0.01, 0.3}, want;
  for (double I : inertial) want.push_back(porosity(law, I));
  porosity_profile(law, inertial);
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(inertial[k], want[k], 2e-16) << k;  // a I^b <= 0.1 here, its bound above < 2e-16
}

}  // namespace
}  // namespace gouge::continuum
