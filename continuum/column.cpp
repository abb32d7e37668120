#include "continuum/column.hpp"

#include <algorithm>

namespace gouge::continuum {

LocalLaw local_law(const Laws& laws, const ModelSpec& model) {
  LocalLaw law;
  law.friction = laws.friction;
  law.dilatancy = laws.dilatancy;
  law.critical_porosity_excess = laws.critical_porosity_excess;
  law.barrier = model.kind == ModelKind::localizing ? model.dilatancy_barrier : 0.0;
  if (model.local_law == LocalRheology::eq6) law.sbc_shift = laws.c_N, law.sbc_exponent = laws.sbc_exponent;
  return law;
}

Column make_column(const Laws& laws, const ModelSpec& model, double normal_stress, double thickness) {
  Column c;
  c.law = local_law(laws, model);
  c.kind = model.kind == ModelKind::automatic ? ModelKind::ngf : model.kind;
  c.form = c.kind == ModelKind::localizing ? FluidityForm::henann_kamrin : model.form;
  c.amplitude = model.nonlocal_amplitude;
  c.alpha = model.nonlocal_exponent;
  c.bottom = model.bottom;
  c.top = model.top;
  c.normal_stress = normal_stress;
  c.thickness = thickness;
  c.cells = model.cells;
  return c;
}

double fluidity_scale(const Column& c, double mu) {
  const double g_loc = local_fluidity(c.law, std::abs(mu), c.normal_stress);
  const double gb = resolve_wall(c.bottom, c.law, mu, c.normal_stress).fluidity;
  const double gt = resolve_wall(c.top, c.law, mu, c.normal_stress).fluidity;
  const double inertial_rate = std::sqrt(c.normal_stress / units::grain_density);
  return std::max({g_loc, gb, gt, 1e-8 * inertial_rate});
}

}  // namespace gouge::continuum
