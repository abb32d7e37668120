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

struct PowerLawFit {
  FitStatus status = FitStatus::too_few_points;
  double offset = 0, amplitude = 0, exponent = 0;  ///< y = offset + amplitude x^exponent
  Interval offset_ci, amplitude_ci, exponent_ci;   ///< 95%
  double chi2_dof = 0;
  std::size_t points = 0;
  std::string message;
};

/// Weighted fit of y = c + a x^b (sigma: standard errors, > 0). Initial guess (c, a, b).
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                          double c0, double a0, double b0);

/// The same with 95% intervals from `resamples` bootstrap refits (percentile method).
PowerLawFit fit_power_law_bootstrap(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& sigma, double c0, double a0, double b0, int resamples,
                                    std::uint64_t seed);

/// c_N of Eq. 6 from SBC points (mu, N, measured I, its error), the friction law fixed:
/// I = I0(mu) (1 + c_N N^k / (mu - mu_qs)) is linear in c_N (weighted least squares).
struct LinearFit {
  FitStatus status = FitStatus::too_few_points;
  double value = 0;
  Interval ci;
  double chi2_dof = 0;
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
struct ScalingFit {
  FitStatus status = FitStatus::too_few_points;
  double alpha = 0, alpha_err = 0, prefactor = 0;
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
