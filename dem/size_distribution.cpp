#include "dem/size_distribution.hpp"

#include <cmath>

namespace gouge::dem {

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
