#pragma once
// Whether a run is steady: where its start-up transient ends, and a verdict that can say no.
//
// Transient rule (MSER, White 1997): for a series of block means z_1..z_n, the truncation d
// minimises the marginal standard error  sum_{k>d} (z_k - mean_{>d})^2 / (n - d)^2  over
// d < n/2. It balances bias (keeping transient) against variance (keeping too little).
// gouge applies it to the block means of the boundary friction, the global porosity and the
// centre-of-mass velocity, and discards the latest of the three truncations. If the minimum
// lies at the search limit the run never settled.
//
// Verdict (judge_steady): after the cut, each headline quantity (RBC: boundary friction,
// porosity, thickness; SBC: inertial number from the wall velocity, porosity) must
//  (a) pass the drift test of time_series.hpp, |z| <= max_drift_z (default 3), and
//  (b) hold at least min_independent_samples (default 20) independent samples, n / (2 tau).
// Otherwise the run is `transient`, and the reason names the first failing quantity with its
// numbers.
#include <cstddef>
#include <string>
#include <vector>

#include "dem/time_series.hpp"

namespace gouge::dem {

/// Index of the first block to keep, by MSER over blocks [0, n/2).
std::size_t mser_truncation(const std::vector<double>& block_means);

struct SteadyCriteria {
  double max_drift_z = 3.0;
  double min_independent_samples = 20.0;
};

struct NamedSeries {
  std::string name;
  std::vector<double> values;
};

struct QuantityJudgement {
  std::string name;
  SeriesStatistic statistic;
  DriftTest drift;
  bool drifts = false, too_few_samples = false;
};

struct SteadyJudgement {
  bool steady = false;
  std::string reason;  ///< empty when steady; else the first failing quantity and its numbers
  std::vector<QuantityJudgement> quantities;
  SteadyCriteria criteria;  ///< what it was judged by
};

/// Judge values[first, last) of each quantity by (a) and (b).
SteadyJudgement judge_steady(const std::vector<NamedSeries>& quantities, std::size_t first, std::size_t last,
                             const SteadyCriteria& criteria);

}  // namespace gouge::dem
