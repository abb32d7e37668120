#pragma once
// Exact geometry for slab averages: the area of a disk inside a horizontal band, and the
// share of a branch vector's height inside a band (for the contact stress).
#include <algorithm>
#include <cmath>

namespace gouge::dem {

/// Area of the disk (centre height yc, radius r) below the line y = h.
inline double disk_area_below(double yc, double r, double h) {
  const double u = std::clamp((h - yc) / r, -1.0, 1.0);
  return r * r * (std::asin(u) + u * std::sqrt(1.0 - u * u) + 1.5707963267948966);
}

/// Area of the disk inside the band y0 <= y < y1.
inline double disk_band_area(double yc, double r, double y0, double y1) {
  if (yc + r <= y0 || yc - r >= y1) return 0.0;
  return disk_area_below(yc, r, y1) - disk_area_below(yc, r, y0);
}

/// Fraction of the segment between heights ya and yb that lies in y0 <= y < y1. A horizontal
/// segment belongs wholly to the band holding its height.
inline double segment_band_fraction(double ya, double yb, double y0, double y1) {
  const double lo = std::min(ya, yb), hi = std::max(ya, yb);
  if (hi - lo < 1e-12) return (lo >= y0 && lo < y1) ? 1.0 : 0.0;
  return std::max(0.0, std::min(hi, y1) - std::max(lo, y0)) / (hi - lo);
}

}  // namespace gouge::dem
