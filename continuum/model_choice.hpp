#pragma once
// `--model auto`: the cheapest model that meets the scene's stated accuracy
// (model.auto_accuracy, relative, on mu for RBC and on V for SBC).
//   local       where the wall tails are negligible: their share of the velocity, the sum over
//               the two walls of xi / H times that wall's relative excess fluidity |g_w - g_loc|
//               / g_loc (0 for a neumann wall, whose fluidity is not used), is below the
//               accuracy (xi = A d / |mu - mu_s|^alpha), and a steady NGF solve of the same
//               scene confirms it on the quantity asked (mu for RBC, V for SBC);
//   localizing  RBC below the critical inertial number I_c (Eq. 11), where it shows shear
//               bands, but only when its friction is within the accuracy of Eq. 5's at the mean
//               I (the law the DEM follows there; the model is solved to check, ~1 ms). Its
//               dilatancy barrier raises mu in the band regime (0.291 against Eq. 5's 0.261 at
//               H = 48, I = 1e-3), so at the default 2% it is refused and the choice falls to
//               local or NGF by the tail estimate, with the reason;
//   ngf         otherwise.
// SBC within 0.01 of mu_qs is flagged: stopping there is sample-dependent (paper Sect. 4.1)
// and only the DEM can answer.
#include <string>

#include "continuum/column.hpp"
#include "continuum/model_spec.hpp"

namespace gouge::continuum {

struct ModelChoice {
  ModelKind kind = ModelKind::ngf;
  std::string reason;
  bool dem_only = false;
};

/// mu_estimate: the operating friction (RBC: mu(V/H) from Eq. 5; SBC: tau/N). `model` and
/// `wall_velocity` (RBC) are used to solve the localizing model and check it against Eq. 5.
ModelChoice choose_model(const Column& column, const Laws& laws, bool rate_controlled, double mu_estimate,
                         double inertial_estimate, double accuracy, const ModelSpec& model = {},
                         double wall_velocity = 0.0);

/// The wall tails' estimated share of the wall velocity (see above), per wall summed.
double wall_tail_share(const Column& column, double mu);

}  // namespace gouge::continuum
