#pragma once
// The 1D planar-shear column: a layer of thickness H under normal stress N between a fixed
// bottom wall (y = 0) and a top wall (y = H) driven at velocity V (RBC) or shear stress tau
// (SBC). Finite volumes: `cells` cells of width h = H / cells, fluidity g at cell centres,
// velocities at faces. Wall conditions enter through ghost cells (second order).
#include <cmath>
#include <vector>

#include "continuum/fluidity.hpp"
#include "continuum/model_spec.hpp"

namespace gouge::continuum {

/// A wall condition with its fluidity resolved for the current friction (T: double, or a dual
/// number when the wall fluidity follows the friction and the Jacobian needs its slope).
template <class T>
struct BasicWallValue {
  WallKind kind = WallKind::dirichlet;
  T fluidity = 0.0;
  double robin_length = 1.0;
};
using WallValue = BasicWallValue<double>;

struct Column {
  LocalLaw law;
  ModelKind kind = ModelKind::ngf;
  FluidityForm form = FluidityForm::kamrin_koval;
  double amplitude = 0.7;  ///< A
  double alpha = 0.5;      ///< nonlocal exponent
  WallCondition bottom, top;
  double normal_stress = 1e-4;
  double thickness = 96.0;
  int cells = 256;

  double cell_width() const { return thickness / cells; }
  double centre(int j) const { return (j + 0.5) * cell_width(); }
  /// A^2 d^2, zero for the local model.
  double diffusivity() const { return kind == ModelKind::local ? 0.0 : amplitude * amplitude; }
};

/// Build the column of a scene: laws, model, N and H.
Column make_column(const Laws& laws, const ModelSpec& model, double normal_stress, double thickness);

/// The wall's fluidity g_w at friction mu: fixed, g_loc(wall_friction), or ratio x g_loc(|mu|).
template <class T>
BasicWallValue<Real<T>> resolve_wall(const WallCondition& wall, const LocalLaw& law, const T& mu, double pressure) {
  using std::abs;
  BasicWallValue<Real<T>> v;
  v.kind = wall.kind;
  v.robin_length = wall.robin_length;
  if (wall.wall_friction)
    v.fluidity = local_fluidity(law, *wall.wall_friction, pressure);
  else if (wall.fluidity_ratio)
    v.fluidity = *wall.fluidity_ratio * local_fluidity(law, abs(Real<T>(mu)), pressure);
  else
    v.fluidity = wall.fluidity;
  return v;
}

/// Ghost-cell fluidity beyond a wall whose first cell holds g_inner.
template <class F, class T>
T ghost_fluidity(const BasicWallValue<F>& w, const T& g_inner, double h) {
  switch (w.kind) {
    case WallKind::dirichlet:
      return T(2.0 * w.fluidity - g_inner);
    case WallKind::neumann:
      return g_inner;
    case WallKind::robin: {
      // g_face - l dg/dn_in = g_w with g_face = (g_ghost + g_inner)/2, dg/dn_in = (g_inner - g_ghost)/h.
      const double r = w.robin_length / h;
      return T((w.fluidity - g_inner * (0.5 - r)) / (0.5 + r));
    }
  }
  return g_inner;
}

/// Residual of the steady fluidity equation in cell j: A^2 d^2 lap(g) - S(g_j), with the
/// neighbours' values (ghosts at the walls) supplied.
template <class T>
T fluidity_residual(const Column& c, const T& g_below, const T& g, const T& g_above, const T& mu) {
  using std::abs;
  const double h = c.cell_width();
  return c.diffusivity() * (g_below - 2.0 * g + g_above) / (h * h) -
         fluidity_source(c.form, c.law, c.alpha, g, T(abs(mu)), c.normal_stress);
}

/// Typical fluidity scale of the problem (for scaling Newton and tolerances).
double fluidity_scale(const Column& c, double mu);

}  // namespace gouge::continuum
