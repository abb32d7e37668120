#pragma once
// `gouge fit`: Eq. 5 and Eq. 8 from DEM result files (weighted, 95% CIs), c_N of Eq. 6 from
// SBC runs, written as a fit file whose [laws] `gouge solve --laws` reads.
#include <string>
#include <vector>

#include "coupling/fitting.hpp"

namespace gouge {

struct FitOptions {
  std::vector<std::string> inputs;
  std::string output = "fit.toml";
  int bootstrap = 0;  ///< resamples; 0: intervals from the covariance
};

struct FitReport {
  fit::PowerLawFit friction, porosity;
  fit::LinearFit c_N;
  std::size_t runs = 0;
  double inertial_min = 0, inertial_max = 0;
};

FitReport fit_runs(const FitOptions& options);
std::string fit_file_text(const FitReport& report);
int run_fit(const FitOptions& options);

}  // namespace gouge
