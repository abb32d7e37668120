#pragma once
// Grain diameters: a Gaussian around the mean d = 1, clipped to [1 - s, 1 + s] (paper Sect. 3:
// "Gaussian distribution with sigma = 1 while keeping the maximum polydispersity of +-20%").
// Reading: "sigma = 1" cannot be the width in d (that would be uniform after clipping), so the
// width is a parameter, `grains.size_width`, in units of the clip half-width s; the default 1.0
// means sigma = s = 0.2 d, i.e. the clip sits at one standard deviation. Clipping is done by
// redrawing (a truncated Gaussian). Mean diameter is 1 by symmetry.
#include <cstdint>
#include <random>
#include <vector>

namespace gouge::dem {

struct SizeDistribution {
  double spread = 0.2;  ///< s: diameters in [1 - s, 1 + s], 0 <= s < 1
  double width = 1.0;   ///< sigma / s of the underlying Gaussian

  double smallest() const { return 1.0 - spread; }
  double largest() const { return 1.0 + spread; }
};

/// Mean of d^2 over the truncated Gaussian: 1 + Var, Var = sigma^2 (1 - 2 a phi(a) / (2 Phi(a) - 1)),
/// a = s / sigma = 1 / width (the clip narrows the variance; sigma^2 alone overstates E[d^2]).
double mean_square_diameter(const SizeDistribution& sizes);

/// Draw n diameters from the truncated Gaussian with the given engine.
std::vector<double> draw_diameters(const SizeDistribution& sizes, std::size_t n, std::mt19937_64& rng);

}  // namespace gouge::dem
