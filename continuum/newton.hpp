#pragma once
// KINSOL set up for gouge's steady solves: Newton with line search, an exact Jacobian (or
// KINSOL's difference quotients), the scaled residual tolerance of the model, and the result
// flags read the same way for every problem. A NewtonWorkspace keeps everything a solve needs
// (context, vectors, KINSOL memory, matrix and linear solver) between solves of the same size
// on one thread: a sweep or a fit allocates once per thread, not once per point.
#include <memory>
#include <string>

#include "continuum/model_spec.hpp"
#include "continuum/sundials_support.hpp"

namespace gouge::continuum {

/// The linear algebra of a Newton: SUNDIALS's band (any Jacobian, also difference quotients)
/// or gouge's tridiagonal (SBC) and bordered tridiagonal (RBC) solvers (exact Jacobians only).
enum class NewtonAlgebra { band, tridiagonal, bordered_tridiagonal };

struct NewtonWorkspace {
  Context ctx;
  long size = 0;
  NewtonAlgebra algebra = NewtonAlgebra::band;
  bool exact_jacobian = true;
  Vector u, uscale, fscale, constraints;
  KinsolMemory mem;
  Matrix matrix;
  LinearSolver solver;
  double tolerance = 0.0;  ///< the scaled residual norm asked for
};

/// A workspace for `size` unknowns: `band` the half bandwidth for NewtonAlgebra::band;
/// `jacobian` is set only with exact_jacobian (it may be null otherwise).
/// Throws SolverError when SUNDIALS cannot create an object.
std::unique_ptr<NewtonWorkspace> make_newton_workspace(long size, NewtonAlgebra algebra, int band, bool exact_jacobian,
                                                       KINSysFn residual, KINLsJacFn jacobian);

/// This thread's workspace for (slot, size, algebra, Jacobian), made on first use and
/// remade when one of them changes; `slot` tells problems apart (one per residual function).
NewtonWorkspace& thread_newton_workspace(int slot, long size, NewtonAlgebra algebra, int band, bool exact_jacobian,
                                         KINSysFn residual, KINLsJacFn jacobian);

struct NewtonOutcome {
  bool converged = false;
  int flag = 0;
  long iterations = 0;
  double residual_norm = 0.0;
  std::string message;  ///< when not converged
};

/// How KINSol steps: with its line search and the constraints of the workspace (any problem),
/// or, for a problem affine in u whose solution meets the constraints by construction, full
/// Newton steps without the constraint test (the same iterates: there the line search takes the
/// full step and no constraint binds, so both only cost vector operations).
enum class NewtonStepping { line_search, affine };

/// KINSol from the workspace's u (scales and constraints as filled in), with the model's
/// tolerance and iteration limit; `what` names the problem in messages.
NewtonOutcome newton_solve(NewtonWorkspace& w, const ModelSpec& spec, void* user, const char* what,
                           NewtonStepping stepping = NewtonStepping::line_search);

}  // namespace gouge::continuum
