#pragma once
// `--model auto`: the cheapest model that meets the scene's stated accuracy
// (model.auto_accuracy, relative, on mu for RBC and on V for SBC).
//   local       where the wall tails are negligible: their share of the velocity, ~2 xi / H
//               times the wall's excess fluidity, is below the accuracy (xi = A d / |mu - mu_s|^alpha);
//   localizing  RBC below the critical inertial number I_c (Eq. 11): shear bands;
//   ngf         otherwise.
// SBC within 0.01 of mu_qs is flagged: stopping there is sample-dependent (paper Sect. 4.1)
// and only the DEM can answer.
#include <string>

#include "continuum/column.hpp"

namespace gouge::continuum {

struct ModelChoice {
  ModelKind kind = ModelKind::ngf;
  std::string reason;
  bool dem_only = false;
};

/// mu_estimate: the operating friction (RBC: mu(V/H) from Eq. 5; SBC: tau/N).
ModelChoice choose_model(const Column& column, const Laws& laws, bool rate_controlled, double mu_estimate,
                         double inertial_estimate, double accuracy);

}  // namespace gouge::continuum
