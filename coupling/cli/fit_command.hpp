#pragma once
// `gouge fit`: Eq. 5 (RBC runs) and Eq. 8 (RBC and SBC runs, as the paper) from steady DEM
// results, weighted by their errors plus the sample-to-sample scatter of replicates (runs of one
// physical scene: the same scene but for the seed and the run-control keys); c_N of Eq. 6 from
// SBC runs; phi_c - phi_qs and I_c from porosity inside / outside fast zones over the runs with
// I < 1e-3 (the paper's procedure; Eq. 11), with two controls (the runs above the limit, and the
// runs without banded frames); boundary tails fitted with their bulk level, no cut on their length.
// Every interval is given twice, scaled by sqrt(chi2/dof) when > 1 (`_ci95`, the one to quote)
// and from the stated errors alone (`_ci95_stated`), with a bootstrap over replicate groups
// beside them (`_ci95_bootstrap`), and each law's parameters are compared with the paper's
// (fitting.hpp, compare_with_paper). The fit file's [laws] is what `gouge solve --laws` reads.
#include <string>
#include <vector>

#include "coupling/analysis/band_porosity.hpp"
#include "coupling/analysis/fitting.hpp"
#include "coupling/io/result_reader.hpp"

namespace gouge {

struct FitOptions {
  std::vector<std::string> inputs;
  std::string output = "fit.toml";
  int bootstrap = 400;  ///< resamples over replicate groups; 0: none
  /// Runs below this I give phi_c - phi_qs: the paper's quasistatic, banded runs, I < 1e-3.
  double band_inertial_limit = 1e-3;
  /// laws: Eq. 5, 8, 6, 12 and the tails (this file); ngf: the nonlocal model fitted to the
  /// profiles (fit_ngf_command.hpp).
  std::string model = "laws";
  /// Also take runs that ended transient (state "transient": not steady by the steady-state
  /// test); the fit file counts them (runs_transient_included). Stopped, failed and running
  /// runs are always skipped.
  bool include_transient = false;
};

struct FitReport {
  fit::PowerLawFit friction, porosity;
  fit::LinearFit c_N;
  fit::BandPorosity band;
  /// NGF from the DEM's boundary tails: xi = A d (mu - mu_qs)^-alpha over every fitted tail,
  /// and the wall fluidity g_w / g_loc = gammadot(wall) / gammadot(bulk) (1 + amplitude / bulk).
  fit::ScalingFit tails;
  fit::AmplitudeFit tails_at_kk;  ///< A at Kamrin-Koval's alpha = 1/2
  std::size_t tail_count = 0;     ///< tails fitted (converged), resolved or not
  std::size_t tails_resolved = 0;
  /// Each fitted tail: its run's friction, decay length and error (1 sigma), resolved or not.
  std::vector<double> tail_friction, tail_length, tail_length_err;
  std::vector<bool> tail_resolved;
  double wall_fluidity_ratio = 0, wall_fluidity_ratio_err = 0;
  double band_inertial_limit = 0;
  std::size_t runs = 0, runs_rbc = 0, runs_sbc = 0, skipped = 0;
  std::size_t transient_included = 0;  ///< of `runs`, those not steady (FitOptions::include_transient)
  fit::SampleScatter friction_scatter, porosity_scatter;  ///< from replicate runs (seeds)
  double inertial_min = 0, inertial_max = 0;
};

/// The steady DEM runs among `inputs` (others are named on stderr and counted in `skipped`);
/// throws std::invalid_argument for a file that is not a DEM result.
/// The DEM results among `inputs` that are steady (with `transient`, also those that ended
/// transient, counted in `transient_taken`); the others skipped and counted.
std::vector<ResultFile> read_steady_dem_runs(const std::vector<std::string>& inputs, std::size_t& skipped,
                                             bool transient = false, std::size_t* transient_taken = nullptr);

FitReport fit_runs(const FitOptions& options);
std::string fit_file_text(const FitReport& report);
int run_fit(const FitOptions& options);

}  // namespace gouge
