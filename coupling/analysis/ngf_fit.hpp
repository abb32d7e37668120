#pragma once
// The nonlocal fluidity model fitted to DEM runs: its amplitude A (xi = A d / |mu - mu_s|^alpha),
// optionally its exponent alpha, and the wall condition at each wall as a fluidity ratio
// g_w = r g_loc(mu) (a Dirichlet value that follows the friction, the parametrisation gouge's
// continuum already has: model.bottom/top.fluidity_ratio), by weighted least squares of the
// continuum against every given run at once:
//   - the velocity profile at the DEM's slab centres, weighted by the slabs' errors;
//   - mu (RBC: the continuum runs at the run's measured wall velocity) or I (SBC: at its
//     measured friction), weighted by its error.
// The DEM's shear-rate profile is the central difference of its slab velocities (dem/
// run_summary.cpp): it carries nothing the velocity profile does not, and weighting both would
// count the profile's shape twice and make the intervals too narrow (measured: a synthetic
// run's truth fell outside them). So the shear rate is compared, not fitted: the model's
// velocities at the slab centres differenced the same way, its chi2/dof reported.
// The continuum runs on each run's measured thickness and normal stress, Kamrin-Koval form, with
// the laws given (the fit's [laws], or the scene's). Parameters are fitted as logarithms (A and r
// positive); GSL's trust-region least squares with finite-difference Jacobians. Intervals: the
// covariance from the Jacobian at the optimum, scaled by sqrt(chi2/dof) when > 1 (t quantile,
// then mapped through exp), and a percentile bootstrap over runs (whole runs drawn with
// replacement, each refitted). A parameter whose interval spans more than a factor `resolution`
// is not resolved by the runs: the fit is refused, naming it.
#include <cstdint>
#include <string>
#include <vector>

#include "continuum/laws.hpp"
#include "continuum/model_spec.hpp"

namespace gouge::fit {

/// What the fit reads from one DEM run.
struct ProfileRun {
  std::string name;
  bool rate_controlled = true;
  double thickness = 0, normal_stress = 0, wall_velocity = 0;
  double friction = 0, friction_err = 0, inertial_number = 0, inertial_number_err = 0;
  std::vector<double> y, velocity, velocity_err, shear_rate, shear_rate_err;
};

struct NgfFitOptions {
  bool fit_exponent = false;  ///< alpha fitted too (else the base model's)
  int cells = 192;            ///< continuum grid
  int bootstrap = 0;          ///< resamples over runs (0: none)
  std::uint64_t seed = 1;
  double resolution = 100.0;  ///< largest factor a 95% interval may span (high / low)
};

struct NgfParameter {
  std::string key;  ///< the [model] key: nonlocal_amplitude, wall_fluidity_ratio_bottom, ...
  double value = 0;
  double low = 0, high = 0;                ///< 95%, scaled by the misfit
  double low_stated = 0, high_stated = 0;  ///< 95%, the stated errors alone
  double low_bootstrap = 0, high_bootstrap = 0;
};

struct NgfFit {
  bool ok = false;
  std::string message;  ///< why not
  std::vector<NgfParameter> parameters;
  double chi2_dof = 0;
  double shear_rate_chi2_dof = 0;  ///< the shear-rate profile at the fit (the DEM's differences), not fitted
  std::size_t runs = 0, points = 0;
  long solves = 0;  ///< continuum solves, bootstrap included
  double cpu_seconds = 0;
  int bootstrap_resamples = 0;  ///< refits that converged
};

/// Fits the model to the runs; `base` gives the form's other settings (exponent when not
/// fitted, tolerances). Never throws for data it cannot fit: ok = false with the reason.
NgfFit fit_ngf(const std::vector<ProfileRun>& runs, const continuum::Laws& laws, const continuum::ModelSpec& base,
               const NgfFitOptions& options);

/// The continuum's answer for one run at given parameters (what the fit compares with the run):
/// the velocity at the run's y, its shear rate differenced from it as the DEM's is, and mu (RBC)
/// or I (SBC). ok = false when the solve failed.
struct NgfPrediction {
  std::vector<double> velocity, shear_rate;
  double friction = 0, inertial_number = 0;
  bool ok = false;
};
NgfPrediction predict_ngf(const ProfileRun& run, const continuum::Laws& laws, const continuum::ModelSpec& model);

}  // namespace gouge::fit
