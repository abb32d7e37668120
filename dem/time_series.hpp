#pragma once
// Statistics of one correlated time series: its mean, the standard error of the mean from the
// integrated autocorrelation time, the number of independent samples behind it, and a drift test.
//
// Integrated autocorrelation time (in samples), tau = 1/2 + sum_{t=1}^{W} rho(t), with Sokal's
// automatic window: the smallest W >= c tau(W), c = 5 (Sokal, "Monte Carlo methods in
// statistical mechanics", 1997), and Wolff's correction for the bias that subtracting the
// sample mean puts into rho, tau (1 + (2W + 1)/n) (Wolff, Comput. Phys. Commun. 156, 2004).
// Then  var(mean) = 2 tau C(0) / n  and the series holds n / (2 tau) independent samples.
// The window is searched up to n/4 lags: a series correlated longer than that holds fewer than
// about 10 independent samples and is reported with the window at n/4 (`window_reached` false).
//
// Drift test: the kept part split into halves; z = (mean_2 - mean_1) / sqrt(e_1^2 + e_2^2), with
// each half's error from the autocorrelation time and variance of the linearly detrended series
// (so that a drift does not inflate the errors it is tested against).
#include <cstddef>
#include <limits>
#include <vector>

namespace gouge::dem {

inline constexpr std::size_t series_end = std::numeric_limits<std::size_t>::max();

struct SeriesStatistic {
  double mean = 0.0;
  double error = 0.0;                 ///< standard error of the mean
  double autocorrelation_time = 0.5;  ///< integrated, in samples (0.5: uncorrelated)
  double independent_samples = 0.0;   ///< n / (2 tau)
  std::size_t samples = 0;            ///< n
  bool window_reached = true;         ///< Sokal's window found below n/4 lags
};

/// Integrated autocorrelation time of values[first, last) (last = series_end: to the end).
/// Sets *window_reached (when given) as described above.
double integrated_autocorrelation_time(const std::vector<double>& values, std::size_t first = 0,
                                       std::size_t last = series_end, bool* window_reached = nullptr);

/// Mean, error and independent samples of values[first, last).
SeriesStatistic series_statistic(const std::vector<double>& values, std::size_t first = 0,
                                 std::size_t last = series_end);

struct DriftTest {
  double first_half = 0.0, first_half_err = 0.0;
  double second_half = 0.0, second_half_err = 0.0;
  double z = 0.0;  ///< (second - first) / combined error; 0 when the errors vanish
};

/// First half against second half of values[first, last).
DriftTest drift_test(const std::vector<double>& values, std::size_t first = 0, std::size_t last = series_end);

/// Sample standard deviation of values[first, last).
double standard_deviation(const std::vector<double>& values, std::size_t first = 0, std::size_t last = series_end);

}  // namespace gouge::dem
