#pragma once
// Steady-state results of a shear run (the paper's measurements), and the verdict on them.
//
// Procedure, in order:
//  1. The flowing part: all samples, or for a stopped SBC run the samples before its stop
//     window began (a stopped run's statistics never include its stopped tail; its stop time
//     and strain are kept).
//  2. The transient cut: MSER (steady_state.hpp) over the block means of the boundary friction,
//     the porosity and the centre-of-mass velocity, the latest of the three.
//  3. The verdict: a run that reached its strain is `steady` only when the cut lies in the first
//     half and every headline quantity passes judge_steady (RBC: boundary friction, porosity,
//     thickness; SBC: inertial number from the wall velocity, porosity); otherwise `transient`
//     with the reason.
//  4. Every error is the standard error of the mean from the integrated autocorrelation time
//     (time_series.hpp) and comes with its number of independent samples. Profiles use the
//     block means after the cut.
//  5. Momentum balance: in a steady run the stress-tensor friction must equal the boundary
//     friction within 3% or 2 combined standard errors; `momentum_balance` says whether it does.
// summarise_series does 1-4 on the time series alone, so a stored result can be judged again
// from its /series without rerunning it.
#include <cstddef>
#include <string>
#include <vector>

#include "dem/measurements.hpp"
#include "dem/shear_run.hpp"
#include "dem/steady_state.hpp"

namespace gouge::dem {

/// What the verdict on a series needs to know about its run.
struct SeriesContext {
  LoadingMode mode = LoadingMode::rate;
  double normal_stress = 0.0;
  double shear_stress = 0.0;  ///< SBC: the imposed tau
  std::size_t samples_per_block = 20;
  RunState state = RunState::running;  ///< as the run ended (steady: reached its strain)
  double stop_time = 0.0;
  double stop_window_time = 0.0;  ///< run.stop_window inertial times
  SteadyCriteria criteria;
};
SeriesContext series_context(const ShearRun& run);

/// An estimate with its standard error and the independent samples behind the error.
struct Estimate {
  double value = 0.0, error = 0.0, samples = 0.0;
};

/// Headline numbers from the time series.
struct SeriesSummary {
  RunState state = RunState::running;
  std::string reason;  ///< why a finished run is not steady (empty otherwise)
  SteadyJudgement judgement;
  std::size_t first_block = 0, end_block = 0;    ///< complete blocks [first, end) are kept
  std::size_t first_sample = 0, end_sample = 0;  ///< series samples [first, end) are kept
  double transient_strain = 0.0, transient_time = 0.0;
  double flowing_end_time = 0.0;  ///< time of the last kept sample
  double wall_velocity = 0.0, thickness = 0.0, normal_stress = 0.0, nominal_shear_rate = 0.0;
  Estimate inertial_number, friction, friction_boundary, porosity, slip_bottom, slip_top;
  double shear_stress_fluctuation = 0.0;  ///< std(sigma_xy(H)) / N over the kept samples
};
SeriesSummary summarise_series(const std::vector<SeriesSample>& series, const SeriesContext& context);

struct RunSummary : SeriesSummary {
  Estimate friction_stress;                      ///< from the averaged stress tensor (interior slabs)
  Estimate bulk_shear_rate;                      ///< centre of the layer, 1/t0
  std::string momentum_balance = "not_checked";  ///< "ok", "violated" or "not_checked" (not steady)
  double stop_time = 0.0, stop_strain = 0.0;
  // Profiles over slabs, from the kept blocks.
  std::vector<double> y, velocity_x, velocity_x_err, velocity_x_samples, shear_rate, porosity_profile,
      porosity_profile_err, porosity_profile_samples, stress_xy, stress_yy;
};

RunSummary summarise(const ShearRun& run);

/// The momentum-balance check of a steady run: "ok" or "violated".
std::string momentum_balance(const Estimate& stress_friction, const Estimate& boundary_friction);

}  // namespace gouge::dem
