#pragma once
// Steady states of the column (KINSOL: Newton with line search, band linear solver,
// constraint g >= 0, scaling vectors).
//   SBC: mu = tau / N given; solve g(y), then v(y) = integral of mu g.
//   RBC: V given, mu unknown. Unknowns interleaved per cell as (g_j, mu_j, w_j): mu_j is a
//        chain of copies (mu_{j+1} - mu_j = 0) and w_j the cumulative velocity at the face
//        above cell j (w_j - w_{j-1} - h mu_j g_j = 0), closed by w_last = V; the Jacobian
//        keeps bandwidth 3 instead of one dense row.
// With a fixed wall fluidity and the power law, V(mu) is not monotone just above mu_s, so a
// small V can have several roots: the solver follows the physical branch (Newton from the
// local-law guess, else continuation down from 10 V) and counts the roots where V(mu) is
// known in closed form (kamrin_koval, equal dirichlet walls).
#include <string>
#include <vector>

#include "continuum/column.hpp"

namespace gouge::continuum {

enum class SolveStatus { converged, failed };

struct SteadyProfile {
  SolveStatus status = SolveStatus::failed;
  int flag = 0;              ///< last SUNDIALS flag
  long iterations = 0;       ///< Newton iterations (all attempts)
  double residual_norm = 0;  ///< scaled, at the end
  std::string message;       ///< on failure: the call, flag and iteration
  double friction = 0, wall_velocity = 0, inertial_number = 0, thickness = 0, normal_stress = 0;
  int roots = -1;  ///< RBC: number of friction values giving V (-1: not checked)
  std::vector<double> y, fluidity, shear_rate, velocity, porosity;  ///< cell centres
};

/// Steady SBC at friction mu (may be below yield). `initial` seeds Newton when given.
SteadyProfile solve_steady_stress(const Column& column, double mu, const ModelSpec& spec,
                                  const std::vector<double>* initial = nullptr);
/// Steady RBC at wall velocity V.
SteadyProfile solve_steady_rate(const Column& column, double wall_velocity, const ModelSpec& spec);

/// Closed-form V(mu) for uniform mu, kamrin_koval form, equal dirichlet walls g_w:
///   g = g_loc + (g_w - g_loc) cosh((y - H/2)/xi) / cosh(H/(2 xi)),
///   V = mu [g_loc H + 2 xi (g_w - g_loc) tanh(H / (2 xi))].
double analytic_wall_velocity(const Column& column, double mu);
double analytic_fluidity(const Column& column, double mu, double y);

}  // namespace gouge::continuum
