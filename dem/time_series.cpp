#include "dem/time_series.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::dem {

namespace {

constexpr double sokal_window_factor = 5.0;

struct Range {
  std::size_t first, last;
  std::size_t size() const { return last - first; }
};

Range clamp_range(const std::vector<double>& v, std::size_t first, std::size_t last) {
  last = std::min(last, v.size());
  first = std::min(first, last);
  return {first, last};
}

double mean_of(const std::vector<double>& v, Range r) {
  double s = 0.0;
  for (std::size_t k = r.first; k < r.last; ++k) s += v[k];
  return r.size() ? s / static_cast<double>(r.size()) : 0.0;
}

/// C(0) with the 1/n normalisation and tau by Sokal's window with Wolff's bias correction.
struct Autocorrelation {
  double variance = 0.0, tau = 0.5;
  bool window_reached = true;
};

Autocorrelation autocorrelation(const std::vector<double>& v, Range r) {
  Autocorrelation a;
  const std::size_t n = r.size();
  if (n < 2) return a;
  const double m = mean_of(v, r);
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = v[r.first + k] - m;
  double c0 = 0.0;
  for (double x : d) c0 += x * x;
  c0 /= static_cast<double>(n);
  a.variance = c0;
  if (!(c0 > 0.0)) return a;
  const std::size_t max_lag = std::max<std::size_t>(1, n / 4);
  double tau = 0.5;
  std::size_t window = 0;
  a.window_reached = false;
  for (std::size_t t = 1; t <= max_lag; ++t) {
    double c = 0.0;
    for (std::size_t k = 0; k + t < n; ++k) c += d[k] * d[k + t];
    tau += c / static_cast<double>(n) / c0;
    window = t;
    if (static_cast<double>(t) >= sokal_window_factor * tau) {
      a.window_reached = true;
      break;
    }
  }
  tau *= 1.0 + (2.0 * static_cast<double>(window) + 1.0) / static_cast<double>(n);
  a.tau = std::max(0.5, tau);
  return a;
}

/// The series minus its least-squares line, over the range.
std::vector<double> detrended(const std::vector<double>& v, Range r) {
  const std::size_t n = r.size();
  std::vector<double> out(n);
  if (n < 2) {
    for (std::size_t k = 0; k < n; ++k) out[k] = v[r.first + k];
    return out;
  }
  const double tm = 0.5 * static_cast<double>(n - 1), m = mean_of(v, r);
  double stt = 0.0, sty = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) - tm;
    stt += t * t;
    sty += t * (v[r.first + k] - m);
  }
  const double slope = sty / stt;
  for (std::size_t k = 0; k < n; ++k) out[k] = v[r.first + k] - m - slope * (static_cast<double>(k) - tm);
  return out;
}

}  // namespace

double integrated_autocorrelation_time(const std::vector<double>& v, std::size_t first, std::size_t last,
                                       bool* window_reached) {
  const Autocorrelation a = autocorrelation(v, clamp_range(v, first, last));
  if (window_reached) *window_reached = a.window_reached;
  return a.tau;
}

SeriesStatistic series_statistic(const std::vector<double>& v, std::size_t first, std::size_t last) {
  const Range r = clamp_range(v, first, last);
  SeriesStatistic s;
  s.samples = r.size();
  if (s.samples == 0) return s;
  s.mean = mean_of(v, r);
  const Autocorrelation a = autocorrelation(v, r);
  s.autocorrelation_time = a.tau;
  s.window_reached = a.window_reached;
  const double n = static_cast<double>(s.samples);
  s.independent_samples = n / (2.0 * a.tau);
  s.error = s.samples > 1 ? std::sqrt(2.0 * a.tau * a.variance / n) : 0.0;
  return s;
}

DriftTest drift_test(const std::vector<double>& v, std::size_t first, std::size_t last) {
  const Range r = clamp_range(v, first, last);
  DriftTest out;
  const std::size_t n = r.size();
  if (n < 4) return out;
  const std::vector<double> residual = detrended(v, r);
  const Autocorrelation a = autocorrelation(residual, {0, n});
  const std::size_t half = n / 2;
  const Range one{r.first, r.first + half}, two{r.first + half, r.last};
  out.first_half = mean_of(v, one);
  out.second_half = mean_of(v, two);
  const double per_sample = 2.0 * a.tau * a.variance;
  out.first_half_err = std::sqrt(per_sample / static_cast<double>(one.size()));
  out.second_half_err = std::sqrt(per_sample / static_cast<double>(two.size()));
  const double combined = std::hypot(out.first_half_err, out.second_half_err);
  out.z = combined > 0.0 ? (out.second_half - out.first_half) / combined : 0.0;
  return out;
}

double standard_deviation(const std::vector<double>& v, std::size_t first, std::size_t last) {
  const Range r = clamp_range(v, first, last);
  if (r.size() < 2) return 0.0;
  const double m = mean_of(v, r);
  double var = 0.0;
  for (std::size_t k = r.first; k < r.last; ++k) var += (v[k] - m) * (v[k] - m);
  return std::sqrt(var / static_cast<double>(r.size() - 1));
}

}  // namespace gouge::dem
