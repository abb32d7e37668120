#include "continuum/model_choice.hpp"

#include <algorithm>
#include <cstdio>

namespace gouge::continuum {

ModelChoice choose_model(const Column& c, const Laws& laws, bool rate, double mu, double inertial, double accuracy) {
  ModelChoice choice;
  char text[256];
  const double mu_s = c.law.friction.mu_qs;
  const double ic = critical_inertial_number(laws);
  if (!rate && mu - mu_s < 0.01) {
    choice.kind = ModelKind::ngf;
    choice.dem_only = true;
    std::snprintf(
        text, sizeof text,
        "SBC at mu - mu_qs = %.3g < 0.01: flow or arrest is sample-dependent here; NGF shown, trust only the DEM",
        mu - mu_s);
    choice.reason = text;
    return choice;
  }
  if (rate && inertial < ic) {
    choice.kind = ModelKind::localizing;
    std::snprintf(text, sizeof text, "RBC at I = %.3g below I_c = %.3g (Eq. 11): shear bands, localizing model",
                  inertial, ic);
    choice.reason = text;
    return choice;
  }
  // Share of the wall velocity carried by the tails: 2 xi/H x (g_w - g_loc)/g_loc, bounded.
  const double xi = cooperativity_length(c.amplitude, mu, mu_s, c.alpha);
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  const double g_w = std::max(resolve_wall(c.bottom, c.law, mu, c.normal_stress).fluidity,
                              resolve_wall(c.top, c.law, mu, c.normal_stress).fluidity);
  const bool neutral = c.bottom.kind == WallKind::neumann && c.top.kind == WallKind::neumann;
  const double excess = neutral ? 0.0 : std::abs(g_w - g_loc) / std::max(g_loc, 1e-300);
  const double tail_share = 2.0 * xi / c.thickness * excess;
  // mu responds to a relative change of rate r by b * (mu - mu_s) / mu * r.
  const double effect = rate ? c.law.friction.b * (mu - mu_s) / mu * tail_share : tail_share;
  if (effect < accuracy) {
    choice.kind = ModelKind::local;
    std::snprintf(text, sizeof text,
                  "tails negligible: xi = %.3g d, H = %.3g d, estimated effect %.2g < %.2g: local mu(I)", xi,
                  c.thickness, effect, accuracy);
  } else {
    choice.kind = ModelKind::ngf;
    std::snprintf(text, sizeof text, "wall tails matter: xi = %.3g d, H = %.3g d, estimated effect %.2g >= %.2g: NGF",
                  xi, c.thickness, effect, accuracy);
  }
  choice.reason = text;
  return choice;
}

}  // namespace gouge::continuum
