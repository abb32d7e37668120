#include "continuum/model_spec.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace gouge::continuum {

ModelKind model_kind_named(const std::string& name, const std::string& what) {
  if (name == "local") return ModelKind::local;
  if (name == "ngf") return ModelKind::ngf;
  if (name == "localizing") return ModelKind::localizing;
  if (name == "auto") return ModelKind::automatic;
  throw std::invalid_argument(what + " = \"" + name + "\": allowed local, ngf, localizing, auto");
}

const char* to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::local:
      return "local";
    case ModelKind::ngf:
      return "ngf";
    case ModelKind::localizing:
      return "localizing";
    case ModelKind::automatic:
      return "auto";
  }
  return "?";
}

const char* to_string(WallKind kind) {
  switch (kind) {
    case WallKind::dirichlet:
      return "dirichlet";
    case WallKind::neumann:
      return "neumann";
    case WallKind::robin:
      return "robin";
  }
  return "?";
}

namespace {
// Keys and ranges as views (a key may come in two parts, a wall's prefix and its name): a
// model that passes builds no message (sweeps validate every point).
void require(bool ok, std::string_view prefix, std::string_view key, double value, std::string_view range) {
  if (ok && !std::isnan(value)) return;
  std::ostringstream msg;
  msg << prefix << key << " = " << value << ": allowed range " << range;
  throw std::invalid_argument(msg.str());
}
void require(bool ok, std::string_view key, double value, std::string_view range) {
  require(ok, {}, key, value, range);
}
void validate_wall(const WallCondition& w, std::string_view prefix) {
  require(w.fluidity >= 0, prefix, "wall_fluidity", w.fluidity, ">= 0");
  if (w.wall_friction) require(*w.wall_friction > 0, prefix, "wall_friction", *w.wall_friction, "> 0");
  if (w.fluidity_ratio) require(*w.fluidity_ratio >= 0, prefix, "wall_fluidity_ratio", *w.fluidity_ratio, ">= 0");
  require(w.robin_length > 0, prefix, "robin_length", w.robin_length, "> 0");
}
}  // namespace

void validate(const ModelSpec& m, const Laws& laws) {
  require(laws.friction.mu_qs >= 0, "laws.mu_qs", laws.friction.mu_qs, ">= 0");
  require(laws.friction.a > 0, "laws.mu_a", laws.friction.a, "> 0");
  require(laws.friction.b > 0 && laws.friction.b <= 3, "laws.mu_b", laws.friction.b, "(0, 3]");
  require(laws.dilatancy.phi_qs >= 0 && laws.dilatancy.phi_qs < 1, "laws.phi_qs", laws.dilatancy.phi_qs, "[0, 1)");
  require(laws.dilatancy.a > 0, "laws.phi_a", laws.dilatancy.a, "> 0");
  require(laws.dilatancy.b > 0 && laws.dilatancy.b <= 3, "laws.phi_b", laws.dilatancy.b, "(0, 3]");
  require(laws.c_N >= 0, "laws.c_N", laws.c_N, ">= 0");
  require(laws.critical_porosity_excess > 0, "laws.critical_porosity_excess", laws.critical_porosity_excess, "> 0");
  require(m.cells >= 3 && m.cells <= 1000000, "model.cells", m.cells, "[3, 1e6]");
  require(m.nonlocal_amplitude >= 0, "model.nonlocal_amplitude", m.nonlocal_amplitude, ">= 0");
  require(m.nonlocal_exponent > 0 && m.nonlocal_exponent <= 2, "model.nonlocal_exponent", m.nonlocal_exponent,
          "(0, 2]");
  require(m.dilatancy_barrier >= 0, "model.dilatancy_barrier", m.dilatancy_barrier, ">= 0");
  require(m.fluidity_time > 0, "model.fluidity_time", m.fluidity_time, "> 0");
  require(m.dilatancy_strain > 0, "model.dilatancy_strain", m.dilatancy_strain, "> 0");
  require(m.end_strain > 0, "model.end_strain", m.end_strain, "> 0");
  require(m.relative_tolerance > 0 && m.relative_tolerance < 1, "model.relative_tolerance", m.relative_tolerance,
          "(0, 1)");
  require(m.absolute_tolerance > 0, "model.absolute_tolerance", m.absolute_tolerance, "> 0");
  // Above 1e-6 a "converged" state can miss the imposed wall velocity or stress visibly (0.5
  // returned a wall velocity off the imposed one; inf, the initial guess).
  require(m.residual_tolerance > 0 && m.residual_tolerance <= 1e-6, "model.residual_tolerance", m.residual_tolerance,
          "(0, 1e-6]");
  require(m.max_iterations >= 1, "model.max_iterations", m.max_iterations, ">= 1");
  require(m.auto_accuracy > 0 && m.auto_accuracy < 1, "model.auto_accuracy", m.auto_accuracy, "(0, 1)");
  require(m.auto_profile_accuracy > 0 && m.auto_profile_accuracy <= 1, "model.auto_profile_accuracy",
          m.auto_profile_accuracy, "(0, 1]");
  if (m.local_law == LocalRheology::eq6 && (m.form != FluidityForm::kamrin_koval || m.kind == ModelKind::localizing))
    throw std::invalid_argument(
        "model.local_law = \"eq6\": allowed only with fluidity_form = \"kamrin_koval\" and kind local, ngf or auto "
        "(Eq. 6 has no closed-form mu(I) for the henann_kamrin form the localizing model uses)");
  validate_wall(m.bottom, "model.bottom.");
  validate_wall(m.top, "model.top.");
}

}  // namespace gouge::continuum
