#include "dem/size_distribution.hpp"

#include <cmath>

namespace gouge::dem {

double mean_square_diameter(const SizeDistribution& sizes) {
  if (sizes.spread == 0.0) return 1.0;
  const double sigma = sizes.width * sizes.spread;
  const double a = 1.0 / sizes.width;
  const double pdf = std::exp(-0.5 * a * a) / std::sqrt(2.0 * 3.14159265358979323846);
  const double mass = std::erf(a / std::sqrt(2.0));  // 2 Phi(a) - 1
  return 1.0 + sigma * sigma * (1.0 - 2.0 * a * pdf / mass);
}

std::vector<double> draw_diameters(const SizeDistribution& sizes, std::size_t n, std::mt19937_64& rng) {
  std::vector<double> d(n, 1.0);
  if (sizes.spread == 0.0) return d;
  std::normal_distribution<double> gauss(0.0, sizes.width * sizes.spread);
  for (auto& di : d) {
    double offset;
    do offset = gauss(rng);
    while (std::abs(offset) > sizes.spread);
    di = 1.0 + offset;
  }
  return d;
}

}  // namespace gouge::dem
