#pragma once
// Statistics of a steady-state time series: where the start-up transient ends, block means
// and standard errors.
//
// Transient rule (MSER, White 1997): for a series of block means z_1..z_n, the truncation d
// minimises the marginal standard error  sum_{k>d} (z_k - mean_{>d})^2 / (n - d)^2  over
// d < n/2. It balances bias (keeping transient) against variance (keeping too little).
// gouge applies it to the block means of the boundary friction, the global porosity and the
// centre-of-mass velocity, and discards the latest of the three truncations. If the minimum lies at the search limit
// the run never settled: its state is `transient`.
#include <cstddef>
#include <vector>

namespace gouge::dem {

/// Index of the first block to keep, by MSER over blocks [0, n/2).
std::size_t mser_truncation(const std::vector<double>& block_means);

struct MeanAndError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error of the mean from batch means
  std::size_t batches = 0;
};

/// Mean of values[first..] and its standard error from `batches` contiguous batch means
/// (fewer when there are fewer values). The error is 0 with a single batch.
MeanAndError batch_mean(const std::vector<double>& values, std::size_t first, std::size_t batches = 16);

/// Sample standard deviation of values[first..].
double standard_deviation(const std::vector<double>& values, std::size_t first);

}  // namespace gouge::dem
