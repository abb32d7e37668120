#pragma once
// The shear cell's geometry: periodic in x with length L, bounded in y by the walls.
#include <cmath>

namespace gouge::dem {

struct Box {
  double length = 96.0;  ///< L, the period in x (d)

  /// Minimum-image of an x separation.
  double min_image(double dx) const {
    if (dx > 0.5 * length) return dx - length;
    if (dx < -0.5 * length) return dx + length;
    return dx;
  }
  /// Map an x coordinate into [0, L).
  double wrap(double x) const {
    x -= length * std::floor(x / length);
    return x >= length ? x - length : x;
  }
};

}  // namespace gouge::dem
