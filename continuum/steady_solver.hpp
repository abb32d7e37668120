#pragma once
// Steady states of the column (KINSOL: Newton with line search, band linear solver,
// constraint g >= 0, scaling vectors).
//   SBC: mu = tau / N given; solve g(y), then v(y) = integral of mu g.
//   RBC: V given, mu unknown. Unknowns interleaved per cell as (g_j, mu_j, w_j): mu_j is a
//        chain of copies (mu_{j+1} - mu_j = 0) and w_j the cumulative velocity at the face
//        above cell j (w_j - w_{j-1} - h mu_j g_j = 0), closed by w_last = V; the Jacobian
//        keeps bandwidth 3 instead of one dense row.
// Branches under rate control. With a fixed wall fluidity g_w, V(mu) is known in closed form
// (kamrin_koval, equal dirichlet walls): below mu_s, g_loc = 0 and V(mu) = 2 mu xi g_w
// tanh(H / 2 xi) rises from 0 to V(mu_s) = mu_s g_w H (the creeping branch: every V below it
// has one root with mu < mu_s); just above mu_s, V(mu) first falls (the wall term) then rises
// (g_loc), so a V between that minimum and V(mu_s) has two more roots, and a V above V(mu_s)
// has exactly one (above mu_s). The solver returns the flowing, rate-strengthening root when
// there is one (Newton from the local-law guess, else continuation down from 16 V), and the
// creeping root otherwise; every root over (0, mu_max] is reported (`branches`).
#include <string>
#include <vector>

#include "continuum/column.hpp"

namespace gouge::continuum {

/// converged: a steady state meeting the tolerances; unsteady: a transient that ended (end
/// strain) before it became steady, its last profile kept; failed: no usable state.
enum class SolveStatus { converged, unsteady, failed };

struct SteadyProfile {
  SolveStatus status = SolveStatus::failed;
  int flag = 0;              ///< last SUNDIALS flag
  long iterations = 0;       ///< Newton iterations (all attempts)
  double residual_norm = 0;  ///< scaled, at the end
  std::string message;       ///< on failure: the call, flag and iteration
  double friction = 0, wall_velocity = 0, inertial_number = 0, thickness = 0, normal_stress = 0;
  int roots = -1;                ///< RBC: number of friction values giving V over (0, mu_max] (-1: not checked)
  std::vector<double> branches;  ///< RBC: those friction values, ascending (closed form)
  std::vector<double> y, fluidity, shear_rate, velocity, porosity;  ///< cell centres
  double cell_width = 0;  ///< > 0: every cell this high (a steady solve's grid); 0: heights vary (a transient's)
};

/// What a steady solve computes besides the fluidity, shear-rate and velocity profiles (the
/// rest costs more than the solve on fine grids: leave it out where it is not used).
struct SteadyOutputs {
  bool porosity = true;  ///< the porosity profile, Eq. 8 in every cell
  bool branches = true;  ///< RBC: every friction giving V (`branches`, `roots`), a closed-form scan
};

/// Steady SBC at friction mu (may be below yield). `initial` seeds Newton when given.
SteadyProfile solve_steady_stress(const Column& column, double mu, const ModelSpec& spec,
                                  const std::vector<double>* initial = nullptr, const SteadyOutputs& outputs = {});
/// Steady RBC at wall velocity V. The branch scan also runs, whatever `outputs` says, when no
/// flowing root is found (the creeping branch starts from it).
SteadyProfile solve_steady_rate(const Column& column, double wall_velocity, const ModelSpec& spec,
                                const SteadyOutputs& outputs = {});

/// The residual the steady RBC solve drives to zero, unknowns (g_j, mu_j, w_j) interleaved per
/// cell (3 n values); exposed so that tests can check that its Jacobian lies in bandwidth 3.
void steady_rate_residual(const Column& column, double wall_velocity, const double* u, double* f);
/// Its exact Jacobian (the one Newton uses), dense and row-major (3n x 3n), for tests.
std::vector<double> steady_rate_jacobian(const Column& column, double wall_velocity, const double* u);
/// The steady SBC residual at friction mu (n values, unknowns g_j) and its exact Jacobian.
void steady_stress_residual(const Column& column, double mu, const double* g, double* f);
std::vector<double> steady_stress_jacobian(const Column& column, double mu, const double* g);

/// Closed-form V(mu) for uniform mu, kamrin_koval form, equal dirichlet walls g_w:
///   g = g_loc + (g_w - g_loc) cosh((y - H/2)/xi) / cosh(H/(2 xi)),
///   V = mu [g_loc H + 2 xi (g_w - g_loc) tanh(H / (2 xi))].
/// Valid on both sides of mu_s (g_loc = 0 below it).
double analytic_wall_velocity(const Column& column, double mu);
/// Every mu in (0, mu_max] with analytic_wall_velocity = V, ascending (bisection to 1e-13 in mu
/// within the sign changes of a grid that resolves both sides of mu_s).
std::vector<double> analytic_branches(const Column& column, double wall_velocity, double mu_max);
double analytic_fluidity(const Column& column, double mu, double y);

}  // namespace gouge::continuum
