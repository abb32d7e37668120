#include "continuum/newton.hpp"

#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <array>

#include "continuum/band_solver.hpp"
#include "continuum/bordered_tridiagonal.hpp"

namespace gouge::continuum {

std::unique_ptr<NewtonWorkspace> make_newton_workspace(long size, NewtonAlgebra algebra, int band, bool exact_jacobian,
                                                       KINSysFn residual, KINLsJacFn jacobian) {
  auto w = std::make_unique<NewtonWorkspace>();
  w->size = size;
  w->algebra = algebra;
  w->exact_jacobian = exact_jacobian;
  w->u = make_vector(size, w->ctx);
  w->uscale = make_vector(size, w->ctx);
  w->fscale = make_vector(size, w->ctx);
  w->constraints = make_vector(size, w->ctx);
  N_VConst(0.0, w->u.get());
  N_VConst(0.0, w->constraints.get());
  w->mem.reset(KINCreate(w->ctx));
  if (!w->mem) throw SolverError("KINCreate", -1);
  void* mem = w->mem.get();
  check(KINInit(mem, residual, w->u.get()), "KINInit");
  if (algebra == NewtonAlgebra::band) {
    w->matrix.reset(new_band_matrix(size, band, band, w->ctx));
    w->solver.reset(new_band_solver(size, w->ctx));
  } else {
    w->matrix.reset(new_bordered_tridiagonal_matrix(algebra == NewtonAlgebra::bordered_tridiagonal ? size - 1 : size,
                                                    algebra == NewtonAlgebra::bordered_tridiagonal, w->ctx));
    w->solver.reset(new_bordered_tridiagonal_solver(w->ctx));
  }
  if (!w->matrix || !w->solver) throw SolverError("SUNMatrix / SUNLinearSolver creation", -1);
  check(KINSetLinearSolver(mem, w->solver.get(), w->matrix.get()), "KINSetLinearSolver");
  if (exact_jacobian) check(KINSetJacFn(mem, jacobian), "KINSetJacFn");
  check(KINSetScaledStepTol(mem, 1e-14), "KINSetScaledStepTol");
  check(KINSetMaxSetupCalls(mem, 1), "KINSetMaxSetupCalls");  // exact Newton: fresh Jacobian each step
  check(KINSetErrHandlerFn(
            mem, [](int, const char*, const char*, char*, void*) {}, nullptr),
        "KINSetErrHandlerFn");
  return w;
}

NewtonWorkspace& thread_newton_workspace(int slot, long size, NewtonAlgebra algebra, int band, bool exact_jacobian,
                                         KINSysFn residual, KINLsJacFn jacobian) {
  constexpr int slots = 8;
  thread_local std::array<std::unique_ptr<NewtonWorkspace>, slots> cache;
  std::unique_ptr<NewtonWorkspace>& w = cache.at(static_cast<std::size_t>(slot));
  if (!w || w->size != size || w->algebra != algebra || w->exact_jacobian != exact_jacobian)
    w = make_newton_workspace(size, algebra, band, exact_jacobian, residual, jacobian);
  return *w;
}

NewtonOutcome newton_solve(NewtonWorkspace& w, const ModelSpec& spec, void* user, const char* what,
                           NewtonStepping stepping) {
  void* mem = w.mem.get();
  const bool affine = stepping == NewtonStepping::affine;
  check(KINSetUserData(mem, user), "KINSetUserData");
  check(KINSetConstraints(mem, affine ? nullptr : w.constraints.get()), "KINSetConstraints");
  check(KINSetFuncNormTol(mem, spec.residual_tolerance), "KINSetFuncNormTol");
  check(KINSetNumMaxIters(mem, spec.max_iterations), "KINSetNumMaxIters");
  w.tolerance = spec.residual_tolerance;
  NewtonOutcome out;
  out.flag = KINSol(mem, w.u.get(), affine ? KIN_NONE : KIN_LINESEARCH, w.uscale.get(), w.fscale.get());
  KINGetNumNonlinSolvIters(mem, &out.iterations);
  KINGetFuncNorm(mem, &out.residual_norm);
  // KIN_SUCCESS only, or a start or stalled step (KIN_INITIAL_GUESS_OK, KIN_STEP_LT_STPTOL:
  // flags >= 0 too) whose residual does meet the tolerance: a Newton that stalled above it has
  // not converged.
  const int flag = out.flag;
  if (flag == KIN_SUCCESS ||
      ((flag == KIN_INITIAL_GUESS_OK || flag == KIN_STEP_LT_STPTOL) && out.residual_norm <= w.tolerance)) {
    out.converged = true;
    return out;
  }
  const std::string iterations = std::to_string(out.iterations), norm = std::to_string(out.residual_norm);
  if (flag >= 0)
    out.message = std::string(what) + ": Newton stalled (SUNDIALS flag " + std::to_string(flag) + ") after " +
                  iterations + " Newton iterations at scaled residual " + norm + ", above model.residual_tolerance";
  else
    out.message = std::string(what) + ": KINSol returned SUNDIALS flag " + std::to_string(flag) + " after " +
                  iterations + " Newton iterations (scaled residual " + norm + ")";
  return out;
}

}  // namespace gouge::continuum
