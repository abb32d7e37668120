#include "continuum/model_choice.hpp"

#include <algorithm>
#include <cstdio>

#include "continuum/fluidity.hpp"
#include "continuum/steady_solver.hpp"

namespace gouge::continuum {

double wall_tail_share(const Column& c, double mu) {
  const double mu_s = c.law.friction.mu_qs;
  const double xi = cooperativity_length(c.amplitude, mu, mu_s, c.alpha);
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  double share = 0.0;
  for (const WallCondition* wall : {&c.bottom, &c.top}) {
    if (wall->kind == WallKind::neumann) continue;  // no wall fluidity enters
    const double g_w = resolve_wall(*wall, c.law, mu, c.normal_stress).fluidity;
    share += xi / c.thickness * std::abs(g_w - g_loc) / std::max(g_loc, 1e-300);
  }
  return share;
}

ModelChoice choose_model(const Column& c, const Laws& laws, bool rate, double mu, double inertial, double accuracy,
                         const ModelSpec& model, double wall_velocity) {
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
  if (rate && inertial < ic && wall_velocity > 0.0) {
    // Below I_c the localizing model shows bands; take it only if its friction meets the
    // accuracy against Eq. 5 at the mean I (the rate law the DEM follows there, bands and all).
    ModelSpec loc_spec = model;
    loc_spec.kind = ModelKind::localizing;
    loc_spec.form = FluidityForm::henann_kamrin;
    const SteadyProfile loc =
        solve_steady_rate(make_column(laws, loc_spec, c.normal_stress, c.thickness), wall_velocity, loc_spec);
    const double mu_eq5 = friction(laws.friction, inertial);
    if (loc.status == SolveStatus::converged) {
      const double miss = std::abs(loc.friction - mu_eq5) / mu_eq5;
      if (miss < accuracy) {
        choice.kind = ModelKind::localizing;
        std::snprintf(text, sizeof text,
                      "RBC at I = %.3g below I_c = %.3g (Eq. 11): shear bands; localizing mu %.4f within %.2g of "
                      "Eq. 5's %.4f: localizing model",
                      inertial, ic, loc.friction, accuracy, mu_eq5);
        choice.reason = text;
        return choice;
      }
      std::snprintf(text, sizeof text,
                    "RBC at I = %.3g below I_c = %.3g: the localizing model's mu %.4f misses Eq. 5's %.4f by %.2g >= "
                    "%.2g (no bands below; --model localizing shows them); ",
                    inertial, ic, loc.friction, mu_eq5, miss, accuracy);
      choice.reason = text;
    }
  }
  const double xi = cooperativity_length(c.amplitude, mu, mu_s, c.alpha);
  const double tail_share = wall_tail_share(c, mu);
  // mu responds to a relative change of rate r by b * (mu - mu_s) / mu * r.
  const double effect = rate ? c.law.friction.b * (mu - mu_s) / mu * tail_share : tail_share;
  if (effect < accuracy) {
    // The estimate is rough: check it on the quantity asked (mu for RBC, V for SBC) against
    // NGF on this scene, a steady solve of ~1 ms.
    ModelSpec ngf_spec = model, local_spec = model;
    ngf_spec.kind = ModelKind::ngf;
    local_spec.kind = ModelKind::local;
    const Column ngf_column = make_column(laws, ngf_spec, c.normal_stress, c.thickness);
    const Column local_column = make_column(laws, local_spec, c.normal_stress, c.thickness);
    const SteadyProfile full =
        rate ? solve_steady_rate(ngf_column, wall_velocity, ngf_spec) : solve_steady_stress(ngf_column, mu, ngf_spec);
    const SteadyProfile cheap = rate ? solve_steady_rate(local_column, wall_velocity, local_spec)
                                     : solve_steady_stress(local_column, mu, local_spec);
    double miss = 0.0;
    const bool checked = full.status == SolveStatus::converged && cheap.status == SolveStatus::converged &&
                         (rate ? wall_velocity > 0.0 : full.wall_velocity > 0.0);
    if (checked)
      miss = rate ? std::abs(cheap.friction - full.friction) / full.friction
                  : std::abs(cheap.wall_velocity - full.wall_velocity) / full.wall_velocity;
    if (checked && miss >= accuracy) {
      choice.kind = ModelKind::ngf;
      std::snprintf(text, sizeof text,
                    "tails estimated small (xi = %.3g d, H = %.3g d, effect %.2g) but local misses NGF's %s by %.2g >= "
                    "%.2g: NGF",
                    xi, c.thickness, effect, rate ? "mu" : "V", miss, accuracy);
    } else {
      choice.kind = ModelKind::local;
      std::snprintf(text, sizeof text,
                    "tails negligible: xi = %.3g d, H = %.3g d, estimated effect %.2g, %s %.2g < %.2g: local mu(I)", xi,
                    c.thickness, effect, checked ? "checked against NGF:" : "NGF check not possible, estimate",
                    checked ? miss : effect, accuracy);
    }
  } else {
    choice.kind = ModelKind::ngf;
    std::snprintf(text, sizeof text, "wall tails matter: xi = %.3g d, H = %.3g d, estimated effect %.2g >= %.2g: NGF",
                  xi, c.thickness, effect, accuracy);
  }
  choice.reason += text;
  return choice;
}

}  // namespace gouge::continuum
