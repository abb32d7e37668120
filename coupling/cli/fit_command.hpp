#pragma once
// `gouge fit`: Eq. 5 and Eq. 8 from DEM result files (weighted, 95% CIs), c_N of Eq. 6 from
// SBC runs, phi_c - phi_qs and I_c from porosity inside / outside fast zones (Eq. 11, with the
// runs above the limit as control), written as a fit file whose [laws] `gouge solve --laws` reads.
#include <string>
#include <vector>

#include "coupling/analysis/band_porosity.hpp"
#include "coupling/analysis/fitting.hpp"

namespace gouge {

struct FitOptions {
  std::vector<std::string> inputs;
  std::string output = "fit.toml";
  int bootstrap = 0;  ///< resamples; 0: intervals from the covariance
  /// Runs below this I give phi_c - phi_qs (the paper: the quasistatic, banded runs, I < 1e-3);
  /// the default is the paper's own I_c (Eq. 11 with Eq. 12), 6.75e-3.
  double band_inertial_limit = 6.75e-3;
};

struct FitReport {
  fit::PowerLawFit friction, porosity;
  fit::LinearFit c_N;
  fit::BandPorosity band;
  /// NGF from the DEM's boundary tails: xi = A d (mu - mu_qs)^-alpha over every fitted tail,
  /// and the wall fluidity g_w / g_loc = gammadot(wall) / gammadot(bulk) (1 + amplitude / bulk).
  fit::ScalingFit tails;
  fit::AmplitudeFit tails_at_kk;  ///< A at Kamrin-Koval's alpha = 1/2
  std::size_t tail_count = 0;
  double wall_fluidity_ratio = 0, wall_fluidity_ratio_err = 0;
  double band_inertial_limit = 0;
  std::size_t runs = 0;
  fit::SampleScatter friction_scatter, porosity_scatter;  ///< from replicate runs (seeds)
  double inertial_min = 0, inertial_max = 0;
};

FitReport fit_runs(const FitOptions& options);
std::string fit_file_text(const FitReport& report);
int run_fit(const FitOptions& options);

}  // namespace gouge
