#include "dem/walls.hpp"

#include <cmath>
#include <numeric>

namespace gouge::dem {

WallLine make_wall_line(const WallSpec& spec, const SizeDistribution& sizes, double length, std::mt19937_64& rng) {
  WallLine line;
  if (spec.touching) {
    const auto count = static_cast<std::size_t>(std::lround(length));
    line.diameter = draw_diameters(sizes, count, rng);
    const double total = std::accumulate(line.diameter.begin(), line.diameter.end(), 0.0);
    double x = 0.0;
    for (auto& d : line.diameter) {
      d *= length / total;
      line.x.push_back(x + 0.5 * d);
      x += d;
    }
    return line;
  }
  const auto count = static_cast<std::size_t>(std::max(1L, std::lround(length / spec.spacing)));
  line.diameter = draw_diameters(sizes, count, rng);
  for (std::size_t k = 0; k < count; ++k) line.x.push_back((static_cast<double>(k) + 0.5) * length / count);
  return line;
}

}  // namespace gouge::dem
