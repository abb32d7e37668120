// pow over a profile (continuum/vector_pow.hpp) against std::pow, and Eq. 8's porosity profile
// against the scalar law.
#include "continuum/vector_pow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "continuum/laws.hpp"

namespace gouge::continuum {
namespace {

TEST(VectorPow, WithinOneUlpOfStdPow) {
  // I from 1e-14 to 1 (every inertial number a profile holds, 0 included) and the exponents
  // of Eq. 5 and 8; 1 ulp is 2.2e-16 relative. Lengths 0..19 exercise the masked tail.
  std::vector<double> x;
  for (int k = 0; k <= 1400; ++k) x.push_back(std::pow(10.0, -14.0 + 0.01 * k));
  x.push_back(0.0);
  if (vector_pow_available()) std::printf("vector path: libmvec AVX-512\n");
  for (double p : {0.81, 0.85, 1.0 / 0.81, 0.5, 2.0}) {
    std::vector<double> out(x.size());
    pow_each(x.data(), p, out.data(), x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double want = std::pow(x[k], p);
      EXPECT_LE(std::abs(out[k] - want), 2.3e-16 * want) << "x = " << x[k] << ", p = " << p;
    }
  }
  for (std::size_t n = 0; n < 20; ++n) {
    std::vector<double> in(x.begin(), x.begin() + static_cast<long>(n)), out(n + 1, -7.0);
    pow_each(in.data(), 0.85, out.data(), n);
    for (std::size_t k = 0; k < n; ++k) EXPECT_LE(std::abs(out[k] - std::pow(in[k], 0.85)), 2.3e-16 * out[k]);
    EXPECT_EQ(out[n], -7.0) << "wrote past n = " << n;
  }
}

TEST(VectorPow, PorosityProfileIsEq8) {
  const DilatancyLaw law;
  std::vector<double> inertial = {0.0, 1e-6, 3e-4, 0.01, 0.3}, want;
  for (double I : inertial) want.push_back(porosity(law, I));
  porosity_profile(law, inertial);
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(inertial[k], want[k], 1e-16) << k;  // 1 ulp of a I^b < 1e-16
}

}  // namespace
}  // namespace gouge::continuum
