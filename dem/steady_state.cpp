#include "dem/steady_state.hpp"

#include <cmath>
#include <limits>

namespace gouge::dem {

std::size_t mser_truncation(const std::vector<double>& z) {
  const std::size_t n = z.size();
  if (n < 4) return 0;
  // Suffix sums make each candidate O(1).
  std::vector<double> sum(n + 1, 0.0), sum_sq(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    sum[k] = sum[k + 1] + z[k];
    sum_sq[k] = sum_sq[k + 1] + z[k] * z[k];
  }
  std::size_t best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d < n / 2; ++d) {
    const double m = static_cast<double>(n - d);
    const double variance_sum = sum_sq[d] - sum[d] * sum[d] / m;
    const double value = variance_sum / (m * m);
    if (value < best_value) {
      best_value = value;
      best = d;
    }
  }
  return best;
}

MeanAndError batch_mean(const std::vector<double>& v, std::size_t first, std::size_t batches) {
  MeanAndError r;
  if (first >= v.size()) return r;
  const std::size_t n = v.size() - first;
  double total = 0.0;
  for (std::size_t k = first; k < v.size(); ++k) total += v[k];
  r.mean = total / static_cast<double>(n);
  const std::size_t b = std::max<std::size_t>(1, std::min(batches, n));
  r.batches = b;
  if (b < 2) return r;
  const std::size_t per = n / b;
  std::vector<double> means(b, 0.0);
  for (std::size_t q = 0; q < b; ++q) {
    const std::size_t lo = first + q * per, hi = (q + 1 == b) ? v.size() : lo + per;
    for (std::size_t k = lo; k < hi; ++k) means[q] += v[k];
    means[q] /= static_cast<double>(hi - lo);
  }
  double mean_of_means = 0.0;
  for (double m : means) mean_of_means += m;
  mean_of_means /= static_cast<double>(b);
  double var = 0.0;
  for (double m : means) var += (m - mean_of_means) * (m - mean_of_means);
  var /= static_cast<double>(b - 1);
  r.error = std::sqrt(var / static_cast<double>(b));
  return r;
}

double standard_deviation(const std::vector<double>& v, std::size_t first) {
  if (v.size() < first + 2) return 0.0;
  double mean = 0.0;
  for (std::size_t k = first; k < v.size(); ++k) mean += v[k];
  mean /= static_cast<double>(v.size() - first);
  double var = 0.0;
  for (std::size_t k = first; k < v.size(); ++k) var += (v[k] - mean) * (v[k] - mean);
  return std::sqrt(var / static_cast<double>(v.size() - first - 1));
}

}  // namespace gouge::dem
