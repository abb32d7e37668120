#pragma once
// `gouge bench`: throughput figures measured in one process, with the reference codes run
// side by side on the same scene (LAMMPS for the DEM, SciPy for the continuum).
#include <string>

namespace gouge {

struct BenchOptions {
  std::string what = "dem";
  bool quick = false;
  bool skip_reference = false;
  std::string output;  ///< precision: CSV file
};

int run_bench(const BenchOptions& options);
int run_dem_bench(const BenchOptions& options);
int run_continuum_bench(const BenchOptions& options);
int run_precision_bench(const BenchOptions& options);
int run_stability_map(const BenchOptions& options);
/// 1e4 steady SBC points of one scene through the in-process sweep (what gouge.sweep calls).
int run_sweep_bench(const BenchOptions& options);
/// The NGF fit of `gouge fit --model ngf` over 50 synthetic runs.
int run_fit_bench(const BenchOptions& options);

}  // namespace gouge
