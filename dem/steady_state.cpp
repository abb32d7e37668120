#include "dem/steady_state.hpp"

#include <cmath>
#include <cstdio>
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

namespace {

std::string drift_reason(const QuantityJudgement& q) {
  char text[256];
  std::snprintf(text, sizeof text, "%s drifts: first half %.6g +- %.2g, second half %.6g +- %.2g (z = %.1f)",
                q.name.c_str(), q.drift.first_half, q.drift.first_half_err, q.drift.second_half,
                q.drift.second_half_err, q.drift.z);
  return text;
}

std::string samples_reason(const QuantityJudgement& q, double needed) {
  char text[256];
  std::snprintf(text, sizeof text,
                "%s has %.1f independent samples (%zu samples, autocorrelation time %.3g samples), fewer than %g",
                q.name.c_str(), q.statistic.independent_samples, q.statistic.samples, q.statistic.autocorrelation_time,
                needed);
  return text;
}

}  // namespace

SteadyJudgement judge_steady(const std::vector<NamedSeries>& quantities, std::size_t first, std::size_t last,
                             const SteadyCriteria& criteria) {
  SteadyJudgement out;
  out.steady = true;
  out.criteria = criteria;
  for (const NamedSeries& q : quantities) {
    QuantityJudgement j;
    j.name = q.name;
    j.statistic = series_statistic(q.values, first, last);
    j.drift = drift_test(q.values, first, last);
    j.drifts = !(std::abs(j.drift.z) <= criteria.max_drift_z);
    j.too_few_samples = !(j.statistic.independent_samples >= criteria.min_independent_samples);
    if (out.steady && (j.drifts || j.too_few_samples)) {
      out.steady = false;
      out.reason = j.drifts ? drift_reason(j) : samples_reason(j, criteria.min_independent_samples);
    }
    out.quantities.push_back(std::move(j));
  }
  if (quantities.empty()) {
    out.steady = false;
    out.reason = "no quantity to judge";
  }
  return out;
}

}  // namespace gouge::dem
