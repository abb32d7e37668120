#pragma once
// The 1D planar-shear column: a layer of thickness H under normal stress N between a fixed
// bottom wall (y = 0) and a top wall (y = H) driven at velocity V (RBC) or shear stress tau
// (SBC). Finite volumes: `cells` cells of width h = H / cells, fluidity g at cell centres,
// velocities at faces. Wall conditions enter through ghost cells (second order).
#include <vector>

#include "continuum/fluidity.hpp"
#include "continuum/model_spec.hpp"

namespace gouge::continuum {

/// A wall condition with its fluidity resolved for the current friction.
struct WallValue {
  WallKind kind = WallKind::dirichlet;
  double fluidity = 0.0;
  double robin_length = 1.0;
};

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

WallValue resolve_wall(const WallCondition& wall, const LocalLaw& law, double mu, double pressure);

/// Ghost-cell fluidity beyond a wall whose first cell holds g_inner.
inline double ghost_fluidity(const WallValue& w, double g_inner, double h) {
  switch (w.kind) {
    case WallKind::dirichlet:
      return 2.0 * w.fluidity - g_inner;
    case WallKind::neumann:
      return g_inner;
    case WallKind::robin: {
      // g_face - l dg/dn_in = g_w with g_face = (g_ghost + g_inner)/2, dg/dn_in = (g_inner - g_ghost)/h.
      const double r = w.robin_length / h;
      return (w.fluidity - g_inner * (0.5 - r)) / (0.5 + r);
    }
  }
  return g_inner;
}

/// Residual of the steady fluidity equation in cell j: A^2 d^2 lap(g) - S(g_j), with the
/// neighbours' values (ghosts at the walls) supplied.
inline double fluidity_residual(const Column& c, double g_below, double g, double g_above, double mu) {
  const double h = c.cell_width();
  return c.diffusivity() * (g_below - 2.0 * g + g_above) / (h * h) -
         fluidity_source(c.form, c.law, c.alpha, g, std::abs(mu), c.normal_stress);
}

/// Typical fluidity scale of the problem (for scaling Newton and tolerances).
double fluidity_scale(const Column& c, double mu);

}  // namespace gouge::continuum
