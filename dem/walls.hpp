#pragma once
// Walls of glued grains (paper Sect. 2): a line of grains from the same size distribution as
// the layer, centred on one height. The bottom wall is fixed; the top wall is a rigid body.
// Roughness is set by the centre spacing of neighbouring wall grains: `count = round(L /
// spacing)` grains evenly spread (gaps between them when spacing exceeds their diameters), or
// "touching": diameters drawn, then scaled by a common factor so that neighbours just touch
// around the period (sum of diameters = L).
#include <random>
#include <vector>

#include "dem/size_distribution.hpp"

namespace gouge::dem {

struct WallSpec {
  bool touching = false;  ///< neighbours in contact; otherwise `spacing` applies
  double spacing = 1.2;   ///< centre distance of neighbouring wall grains, d (calibrated: docs/physics.md)
};

struct WallLine {
  std::vector<double> x, diameter;
};

/// Grains of one wall along [0, L).
WallLine make_wall_line(const WallSpec& spec, const SizeDistribution& sizes, double length, std::mt19937_64& rng);

}  // namespace gouge::dem
