#pragma once
// The column most continuum tests start from: Eq. 5, N = 1e-4, dirichlet g_w = 2e-4 at both walls.
#include "continuum/column.hpp"

namespace gouge::continuum::testing {

inline Column ngf_column(int cells, double thickness) {
  Column c;
  c.law = local_law(Laws{}, ModelSpec{});
  c.normal_stress = 1e-4;
  c.thickness = thickness;
  c.cells = cells;
  c.bottom.fluidity = c.top.fluidity = 2e-4;
  return c;
}

}  // namespace gouge::continuum::testing
