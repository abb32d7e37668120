#pragma once
// Transients of the column (IDA: DAE, consistent initial conditions by IDACalcIC, exact band
// Jacobian from dual numbers, or SUNDIALS's difference quotients with model.jacobian).
//
// Unknowns per cell j, interleaved in this order: mu_j (friction = tau_j / N, algebraic), g_j
// (fluidity), phi_j (porosity), v_j (x velocity of the face above cell j); one more, last: X,
// the top wall's travel.
//   momentum   m dv_j/dt = N (mu_{j+1} - mu_j),  m = rho (1 - phi) h: solid mass per length
//              between cell centres (constant: cells are material cells)
//   fluidity   gammadot_j - mu_j (g_j + g_floor) = 0        (algebraic, gammadot = dv/dy)
//   dynamics   t_g dg_j/dt = A^2 d^2 lap(g) - S(g_j)         (fluidity.hpp)
//   dilatancy  dphi_j/dt = |gammadot_j| / gamma_phi (phi(I_j) - phi_j)   (toward Eq. 8)
//   thickness  h_j = h0 (1 - phi0) / (1 - phi_j): the layer thickens as it dilates
//   top wall   RBC: v_top = V (1 - exp(-t / t_ramp)) (algebraic);
//              SBC: (m_w + m/2) dv_top/dt = tau - N mu_top
// t_g = fluidity_time x the inertial time d sqrt(rho/N); g_floor = 1e-12 of the fluidity scale
// keeps the algebraic row regular where the material is jammed (g -> 0).
#include <string>
#include <vector>

#include "continuum/column.hpp"
#include "continuum/steady_solver.hpp"

namespace gouge::continuum {

enum class Drive { rate, stress };
enum class TransientState { steady, stopped, transient, failed };
const char* to_string(TransientState state);

struct TransientOptions {
  Drive drive = Drive::rate;
  double wall_velocity = 1e-3;    ///< RBC
  double shear_stress = 0.0;      ///< SBC: tau
  double initial_fluidity = 0.0;  ///< 0: 1e-3 of the fluidity scale
  double initial_porosity = -1;   ///< < 0: phi_qs
  bool dilatancy = true;          ///< porosity (and thickness) evolve
  /// false (SBC only): quasistatic momentum, the stress is uniform and equal to tau at all
  /// times and v follows from gammadot = mu g (the fluidity start-up alone).
  bool inertia = true;
  double wall_mass = 1.0;  ///< top wall mass per length (SBC)
  double ramp_time = 5.0;  ///< RBC start-up ramp, in inertial times
  double max_time = 0.0;   ///< 0: end_strain (RBC) or 1e6 inertial times (SBC)
  int outputs_per_decade = 20;
  double steady_tolerance = 1e-7;  ///< relative change of v between outputs that counts as steady
};

struct TransientResult {
  TransientState state = TransientState::failed;
  std::string message;
  int flag = 0;
  long steps = 0;
  /// IDA's counters over the run: residual and Jacobian evaluations, error-test and nonlinear
  /// convergence failures (with `steps`, what a tolerance or step-size choice is judged by).
  long residuals = 0, jacobians = 0, error_test_failures = 0, convergence_failures = 0;
  // Series at output times.
  std::vector<double> time, strain, top_velocity_x, thickness, friction_boundary, porosity, com_velocity_x;
  // Final profile (cell centres) and summary.
  SteadyProfile final_profile;
  std::vector<std::vector<double>> velocity_frames;  ///< v at cell centres at each output
};

TransientResult solve_transient(const Column& column, const ModelSpec& spec, const TransientOptions& options);

/// The DAE IDA integrates, F(t, y, y') = 0 (unknowns as above, transient_size values), and its
/// exact iteration matrix dF/dy + cj dF/dy' (dense, row-major), for tests.
long transient_size(const Column& column);
void transient_residual(const Column& column, const ModelSpec& spec, const TransientOptions& options, double t,
                        const double* y, const double* yp, double* r);
std::vector<double> transient_jacobian(const Column& column, const ModelSpec& spec, const TransientOptions& options,
                                       double t, double cj, const double* y, const double* yp);

/// Width of the narrowest window holding `share` of the velocity jump across a profile (the
/// localization index of docs/continuum.md) and the window's centre.
struct BandMeasure {
  double width = 0, centre = 0;
};
/// Share of the layer shearing faster than the mean rate V/H (the paper's "inside a band",
/// Sect. 6): ~1 for uniform shear, w/H for a band of width w.
double band_fraction(const std::vector<double>& shear_rate, double mean_rate);
/// Width of a band's steepest edge: distance between the heights where the shear rate crosses
/// 10% and 90% of its maximum, on the side facing the larger static zone. A local (A = 0) model
/// with a softening law has edges one cell wide: the width halves with the grid.
double band_edge_width(const std::vector<double>& y, const std::vector<double>& shear_rate);
BandMeasure narrowest_window(const std::vector<double>& y, const std::vector<double>& shear_rate, double cell_width,
                             double share = 0.8);

}  // namespace gouge::continuum
