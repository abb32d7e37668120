#pragma once
// Fitting laws to data (GSL nonlinear least squares): the power laws of Eqs. 5 and 8,
// y = c + a x^b, weighted by standard errors, with 95% confidence intervals from the
// covariance (t quantile) or from a bootstrap; the c_N of Eq. 6; exponential boundary tails.
#include <cstdint>
#include <string>
#include <vector>

namespace gouge::fit {

enum class FitStatus { converged, not_converged, too_few_points };
const char* to_string(FitStatus status);

struct Interval {
  double low = 0, high = 0;
};

/// Intervals of a fit. `ci` are the ones to quote: from the covariance scaled by
/// sqrt(chi2/dof) when chi2/dof > 1 (the data scatter more than their stated errors; as SciPy's
/// curve_fit with absolute_sigma=False), else from the stated errors; `stated` are always from
/// the stated errors alone; `bootstrap` (when run) are percentile intervals of refits to
/// resamples of whole replicate groups (bootstrap_over_groups).
struct PowerLawFit {
  FitStatus status = FitStatus::too_few_points;
  double offset = 0, amplitude = 0, exponent = 0;                      ///< y = offset + amplitude x^exponent
  Interval offset_ci, amplitude_ci, exponent_ci;                       ///< 95%, scaled by the misfit (see above)
  Interval offset_ci_stated, amplitude_ci_stated, exponent_ci_stated;  ///< 95%, stated errors
  Interval offset_ci_bootstrap, amplitude_ci_bootstrap, exponent_ci_bootstrap;  ///< 95%, over groups
  int bootstrap_resamples = 0;  ///< refits that converged (0: no bootstrap)
  double chi2_dof = 0;
  double misfit_scale = 1;  ///< sqrt(max(1, chi2/dof)), the factor between ci and ci_stated
  std::size_t points = 0;
  std::string message;
};

/// Weighted fit of y = c + a x^b (sigma: standard errors, > 0). Initial guess (c, a, b).
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                          double c0, double a0, double b0);

/// Adds bootstrap intervals to a converged fit: `resamples` refits, each to groups drawn with
/// replacement (a group: the runs of one physical scene, its seeds), percentile method.
void bootstrap_over_groups(PowerLawFit& fit, const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& sigma, const std::vector<std::size_t>& group, int resamples,
                           std::uint64_t seed);

/// A fitted value against the paper's (value +- half-width, 95%): "consistent" when the
/// intervals overlap and gouge's is at most 3x as wide as the paper's, "differs" when they do not
/// overlap, otherwise "not decided"; `width_ratio` is gouge's width over the paper's.
struct PaperComparison {
  std::string verdict;
  double width_ratio = 0;
};
PaperComparison compare_with_paper(Interval gouge, double paper_value, double paper_half_width);

/// c_N of Eq. 6 from SBC points (mu, N, measured I, its error), the friction law fixed:
/// I = I0(mu) (1 + c_N N^k / (mu - mu_qs)) is linear in c_N (weighted least squares).
struct LinearFit {
  FitStatus status = FitStatus::too_few_points;
  double value = 0;
  Interval ci;         ///< 95%, scaled by sqrt(chi2/dof) when > 1
  Interval ci_stated;  ///< 95%, from the stated errors alone
  double chi2_dof = 0;
  std::size_t points = 0;
};
LinearFit fit_sbc_shift(const std::vector<double>& mu, const std::vector<double>& normal_stress,
                        const std::vector<double>& inertial, const std::vector<double>& inertial_err, double mu_qs,
                        double a, double b, double exponent);

/// Exponential tail of the excess shear rate near a wall:
/// gammadot(y) - bulk = amplitude exp(-distance / length), fitted where the excess exceeds
/// `floor_fraction` of its wall value, over at most `max_distance` from the wall.
struct TailFit {
  FitStatus status = FitStatus::too_few_points;
  double length = 0, length_err = 0, amplitude = 0;
  std::size_t points = 0;
};
/// wall = 0: bottom (distance = y), 1: top (distance = H - y). `bulk` is the far-field rate.
TailFit fit_tail(const std::vector<double>& y, const std::vector<double>& shear_rate, double thickness, int wall,
                 double bulk, double max_distance, double floor_fraction = 0.05);

/// A boundary tail and the bulk level it decays to, fitted together over the half of the layer
/// nearer the wall, gammadot(d) = bulk + amplitude exp(-d / length) (d: distance from the wall),
/// weighted by the shear-rate errors (unit weights where none are given). No cut on the length:
/// a long tail is fitted as any other and carries its own (large) error. Errors (1 sigma) from
/// the covariance scaled by sqrt(chi2/dof) when > 1. `resolved`: the length lies below a
/// quarter of the layer and its relative error below 1 (else the tail cannot be told from the
/// bulk); unresolved tails are reported, and a scaling fit weights them by their errors.
struct BulkTailFit {
  FitStatus status = FitStatus::too_few_points;
  double bulk = 0, bulk_err = 0, amplitude = 0, length = 0, length_err = 0, chi2_dof = 0;
  std::size_t points = 0;
  bool resolved = false;
};
BulkTailFit fit_tail_with_bulk(const std::vector<double>& y, const std::vector<double>& shear_rate,
                               const std::vector<double>& shear_rate_err, double thickness, int wall);

/// Errors of the central-difference shear rate of a velocity profile with errors (slabs taken
/// as independent): sqrt(e_{k+1}^2 + e_{k-1}^2) / (y_{k+1} - y_{k-1}), one-sided at the ends.
std::vector<double> shear_rate_errors(const std::vector<double>& y, const std::vector<double>& velocity_err);

/// Sample-to-sample scatter from replicates (runs that differ only in their seed): the pooled
/// excess of each group's variance over its mean squared batch error,
///   sigma_s^2 = max(0, sum_g (n_g - 1) (s_g^2 - mean_g err^2) / sum_g (n_g - 1)),
/// s_g^2 the group's sample variance. A point alone in its group contributes nothing.
struct SampleScatter {
  double sigma = 0;
  std::size_t groups = 0, runs = 0;  ///< groups with >= 2 runs, and the runs in them
};
SampleScatter sample_scatter(const std::vector<double>& values, const std::vector<double>& errors,
                             const std::vector<std::size_t>& group);

/// Mean of values and its standard error (sample std / sqrt(n); 0 for fewer than two values).
struct MeanError {
  double mean = 0, error = 0;
};
MeanError mean_with_error(const std::vector<double>& values);

/// Mean shear rate over the middle half of the layer (|y - H/2| <= H/4): the far field of the tails.
double central_shear_rate(const std::vector<double>& y, const std::vector<double>& shear_rate, double thickness);

/// Power law xi = c (mu - mu_qs)^-alpha across runs (log-log weighted line): alpha and c (= A).
/// `resolved`: the tails span mu - mu_qs by at least a factor 3 and alpha is known to +-0.25
/// (one standard error), enough to tell the paper's 0.4-0.5 from 0; otherwise "not resolved".
struct ScalingFit {
  FitStatus status = FitStatus::too_few_points;
  double alpha = 0, alpha_err = 0, prefactor = 0;
  std::size_t points = 0;
  double excess_min = 0, excess_max = 0;  ///< range of mu - mu_qs over the tails used
  bool resolved = false;
};
ScalingFit fit_tail_scaling(const std::vector<double>& mu, const std::vector<double>& length,
                            const std::vector<double>& length_err, double mu_qs);

/// The same with alpha fixed: A = weighted mean of xi (mu - mu_qs)^alpha, with its standard error.
struct AmplitudeFit {
  FitStatus status = FitStatus::too_few_points;
  double prefactor = 0, prefactor_err = 0;
};
AmplitudeFit fit_tail_amplitude(const std::vector<double>& mu, const std::vector<double>& length,
                                const std::vector<double>& length_err, double mu_qs, double alpha);

}  // namespace gouge::fit
