#include "continuum/steady_solver.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/dual.hpp"
#include "continuum/sundials_support.hpp"

namespace gouge::continuum {

namespace {

struct StressProblem {
  const Column* column;
  double mu;
  WallValue bottom, top;
  // mu is uniform under SBC, so the Kamrin-Koval source |mu - mu_s|^(2 alpha) (g - g_loc) is
  // linear in g with coefficients computed once per solve, not once per cell and evaluation.
  double cooperativity = 0, local_fluidity = 0;
};

StressProblem stress_problem(const Column& c, double mu) {
  StressProblem p{&c, mu, resolve_wall(c.bottom, c.law, mu, c.normal_stress),
                  resolve_wall(c.top, c.law, mu, c.normal_stress)};
  p.cooperativity = cooperativity(std::abs(mu), c.law.friction.mu_qs, c.alpha);
  p.local_fluidity = local_fluidity(c.law, std::abs(mu), c.normal_stress);
  return p;
}

/// Row j of the SBC residual F_j = A^2 lap g - S(g_j) at fixed mu, from g_{j-1}, g_j, g_{j+1}
/// (the neighbours beyond a wall are its ghosts).
template <class T>
T stress_row(const StressProblem& p, int j, const T& below, const T& g, const T& above) {
  const Column& c = *p.column;
  const double h = c.cell_width();
  const T lo = j > 0 ? below : ghost_fluidity(p.bottom, g, h);
  const T hi = j + 1 < c.cells ? above : ghost_fluidity(p.top, g, h);
  if (c.form == FluidityForm::kamrin_koval)
    return c.diffusivity() * (lo - 2.0 * g + hi) / (h * h) - p.cooperativity * (g - p.local_fluidity);
  return fluidity_residual(c, lo, g, hi, T(p.mu));
}

void stress_residual(const StressProblem& p, const double* g, double* f) {
  const int n = p.column->cells;
  for (int j = 0; j < n; ++j) f[j] = stress_row(p, j, j > 0 ? g[j - 1] : 0.0, g[j], j + 1 < n ? g[j + 1] : 0.0);
}

/// The exact tridiagonal Jacobian, row j from g_{j-1}, g_j, g_{j+1} seeded.
template <class Put>
void stress_jacobian(const StressProblem& p, const double* g, Put&& put) {
  using D = Dual<3>;
  const int n = p.column->cells;
  for (int j = 0; j < n; ++j) {
    const D row =
        stress_row(p, j, D::seed(j > 0 ? g[j - 1] : 0.0, 0), D::seed(g[j], 1), D::seed(j + 1 < n ? g[j + 1] : 0.0, 2));
    for (int k = 0; k < 3; ++k) {
      const int col = j + k - 1;
      if (col >= 0 && col < n) put(j, col, row.d[k]);
    }
  }
}

int stress_callback(N_Vector u, N_Vector f, void* user) {
  stress_residual(*static_cast<const StressProblem*>(user), N_VGetArrayPointer(u), N_VGetArrayPointer(f));
  return 0;
}

int stress_jacobian_callback(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  SUNMatZero(J);
  stress_jacobian(*static_cast<const StressProblem*>(user), N_VGetArrayPointer(u),
                  [J](long row, long col, double v) { SM_ELEMENT_B(J, row, col) = v; });
  return 0;
}

struct RateProblem {
  const Column* column;
  double wall_velocity;
};

/// What the three rows of cell j read: (g, w) of the cell below, (g, mu, w) of the cell, (g,
/// mu) of the cell above. Unknowns per cell j: [3j] g_j, [3j+1] mu_j, [3j+2] w_j (velocity at
/// the face above cell j).
template <class T>
struct RateStencil {
  T g_below, w_below, g, mu, w, g_above, mu_above;
};
constexpr int rate_stencil_size = 7;
/// Offsets of the stencil's unknowns from 3j, in RateStencil's order.
constexpr int rate_stencil_offset[rate_stencil_size] = {-3, -1, 0, 1, 2, 3, 4};

template <class T>
void rate_rows(const RateProblem& p, int j, const RateStencil<T>& s, T* f) {
  const Column& c = *p.column;
  const int n = c.cells;
  const double h = c.cell_width();
  const double V = p.wall_velocity;
  // Each wall reads the friction of its own cell: a wall value that depends on mu (a fluidity
  // ratio or a wall friction) then stays inside the Jacobian's band (the top wall reading
  // u[1] sat 3n - 4 columns off the diagonal).
  T below = s.g_below, above = s.g_above;
  if (j == 0) below = ghost_fluidity(resolve_wall(c.bottom, c.law, s.mu, c.normal_stress), s.g, h);
  if (j + 1 == n) above = ghost_fluidity(resolve_wall(c.top, c.law, s.mu, c.normal_stress), s.g, h);
  f[0] = fluidity_residual(c, below, s.g, above, s.mu);
  f[1] = j + 1 < n ? T(s.mu_above - s.mu) : T((s.w - V) / V);
  f[2] = (s.w - s.w_below - h * s.mu * s.g) / V;
}

/// Cell j's stencil read from u; unknowns beyond the column read 0 (rate_rows never uses them).
RateStencil<double> rate_stencil(const double* u, int j, int n) {
  RateStencil<double> s{};
  double* slot = &s.g_below;
  for (int k = 0; k < rate_stencil_size; ++k) {
    const long at = 3L * j + rate_stencil_offset[k];
    slot[k] = at >= 0 && at < 3L * n ? u[at] : 0.0;
  }
  if (j == 0) s.w_below = 0.0;  // the bottom wall is at rest
  return s;
}

void rate_residual(const RateProblem& p, const double* u, double* f) {
  const int n = p.column->cells;
  for (int j = 0; j < n; ++j) rate_rows(p, j, rate_stencil(u, j, n), f + 3 * j);
}

template <class Put>
void rate_jacobian(const RateProblem& p, const double* u, Put&& put) {
  using D = Dual<rate_stencil_size>;
  const int n = p.column->cells;
  for (int j = 0; j < n; ++j) {
    const RateStencil<double> v = rate_stencil(u, j, n);
    RateStencil<D> s;
    const double* from = &v.g_below;
    D* to = &s.g_below;
    for (int k = 0; k < rate_stencil_size; ++k) to[k] = D::seed(from[k], k);
    D rows[3];
    rate_rows(p, j, s, rows);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < rate_stencil_size; ++k) {
        const long col = 3L * j + rate_stencil_offset[k];
        if (col >= 0 && col < 3L * n && rows[r].d[k] != 0.0) put(3L * j + r, col, rows[r].d[k]);
      }
  }
}

int rate_callback(N_Vector u, N_Vector f, void* user) {
  const auto* p = static_cast<const RateProblem*>(user);
  const double* x = N_VGetArrayPointer(u);
  if (!(x[1] > 0.0)) return 1;  // recoverable: friction must stay positive
  rate_residual(*p, x, N_VGetArrayPointer(f));
  return 0;
}

int rate_jacobian_callback(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  SUNMatZero(J);
  rate_jacobian(*static_cast<const RateProblem*>(user), N_VGetArrayPointer(u),
                [J](long row, long col, double v) { SM_ELEMENT_B(J, row, col) = v; });
  return 0;
}

void fill_profile(SteadyProfile& out, const Column& c, double mu, const std::vector<double>& g) {
  const int n = c.cells;
  const double h = c.cell_width();
  out.friction = mu;
  out.thickness = c.thickness;
  out.normal_stress = c.normal_stress;
  out.y.resize(n);
  out.fluidity = g;
  out.shear_rate.resize(n);
  out.velocity.resize(n);
  out.porosity.resize(n);
  double face = 0.0;
  for (int j = 0; j < n; ++j) {
    out.y[j] = c.centre(j);
    out.shear_rate[j] = mu * g[j];
    out.velocity[j] = face + 0.5 * h * out.shear_rate[j];
    face += h * out.shear_rate[j];
    out.porosity[j] = porosity(c.law.dilatancy, inertial_number_of(out.shear_rate[j], c.normal_stress));
  }
  out.wall_velocity = face;
  out.inertial_number = units::inertial_number(face, c.thickness, c.normal_stress);
}

struct Newton {
  KinsolMemory mem;
  Matrix matrix;
  LinearSolver solver;
  double tolerance = 0.0;  ///< the scaled residual norm asked for
};

Newton make_newton(SUNContext ctx, const Vector& u, int band, const ModelSpec& spec, KINSysFn fn, KINLsJacFn jacobian,
                   void* user, const Vector* constraints) {
  Newton k;
  k.mem.reset(KINCreate(ctx));
  if (!k.mem) throw SolverError("KINCreate", -1);
  check(KINInit(k.mem.get(), fn, u.get()), "KINInit");
  check(KINSetUserData(k.mem.get(), user), "KINSetUserData");
  if (constraints) check(KINSetConstraints(k.mem.get(), constraints->get()), "KINSetConstraints");
  k.matrix.reset(SUNBandMatrix(N_VGetLength(u.get()), band, band, ctx));
  k.solver.reset(SUNLinSol_Band(u.get(), k.matrix.get(), ctx));
  check(KINSetLinearSolver(k.mem.get(), k.solver.get(), k.matrix.get()), "KINSetLinearSolver");
  if (spec.exact_jacobian) check(KINSetJacFn(k.mem.get(), jacobian), "KINSetJacFn");
  check(KINSetFuncNormTol(k.mem.get(), spec.residual_tolerance), "KINSetFuncNormTol");
  k.tolerance = spec.residual_tolerance;
  check(KINSetScaledStepTol(k.mem.get(), 1e-14), "KINSetScaledStepTol");
  check(KINSetNumMaxIters(k.mem.get(), spec.max_iterations), "KINSetNumMaxIters");
  check(KINSetMaxSetupCalls(k.mem.get(), 1), "KINSetMaxSetupCalls");  // exact Newton: fresh Jacobian each step
  check(KINSetErrHandlerFn(
            k.mem.get(), [](int, const char*, const char*, char*, void*) {}, nullptr),
        "KINSetErrHandlerFn");
  return k;
}

/// Run KINSol; record flag, iterations and the residual norm.
bool newton_solve(Newton& k, const Vector& u, const Vector& uscale, const Vector& fscale, SteadyProfile& out,
                  const char* what) {
  const int flag = KINSol(k.mem.get(), u.get(), KIN_LINESEARCH, uscale.get(), fscale.get());
  long iterations = 0;
  KINGetNumNonlinSolvIters(k.mem.get(), &iterations);
  KINGetFuncNorm(k.mem.get(), &out.residual_norm);
  out.iterations += iterations;
  out.flag = flag;
  // KIN_SUCCESS only, or a start or stalled step (KIN_INITIAL_GUESS_OK, KIN_STEP_LT_STPTOL:
  // flags >= 0 too) whose residual does meet the tolerance: a Newton that stalled above it has
  // not converged.
  if (flag == KIN_SUCCESS) return true;
  if ((flag == KIN_INITIAL_GUESS_OK || flag == KIN_STEP_LT_STPTOL) && out.residual_norm <= k.tolerance) return true;
  if (flag >= 0) {
    out.message = std::string(what) + ": Newton stalled (SUNDIALS flag " + std::to_string(flag) + ") after " +
                  std::to_string(iterations) + " Newton iterations at scaled residual " +
                  std::to_string(out.residual_norm) + ", above model.residual_tolerance";
    return false;
  }
  out.message = std::string(what) + ": KINSol returned SUNDIALS flag " + std::to_string(flag) + " after " +
                std::to_string(iterations) + " Newton iterations (scaled residual " +
                std::to_string(out.residual_norm) + ")";
  return false;
}

bool finite(const double* x, long n) {
  for (long k = 0; k < n; ++k)
    if (!std::isfinite(x[k])) return false;
  return true;
}

}  // namespace

double analytic_fluidity(const Column& c, double mu, double y) {
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  const double g_w = resolve_wall(c.bottom, c.law, mu, c.normal_stress).fluidity;
  const double xi = cooperativity_length(c.amplitude, mu, c.law.friction.mu_qs, c.alpha);
  const double H = c.thickness;
  return g_loc + (g_w - g_loc) * std::cosh((y - 0.5 * H) / xi) / std::cosh(0.5 * H / xi);
}

double analytic_wall_velocity(const Column& c, double mu) {
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  const double g_w = resolve_wall(c.bottom, c.law, mu, c.normal_stress).fluidity;
  const double xi = cooperativity_length(c.amplitude, mu, c.law.friction.mu_qs, c.alpha);
  const double H = c.thickness;
  return mu * (g_loc * H + 2.0 * xi * (g_w - g_loc) * std::tanh(0.5 * H / xi));
}

std::vector<double> analytic_branches(const Column& c, double V, double mu_max) {
  const double mu_s = c.law.friction.mu_qs;
  // Grid: logarithmic in |mu - mu_s| on both sides (the structure is near mu_s), from 1e-9.
  std::vector<double> grid;
  constexpr int per_side = 200;
  for (int k = per_side; k >= 0; --k) grid.push_back(mu_s - 1e-9 * std::pow(mu_s / 1e-9, k / double(per_side)));
  grid.front() = 1e-6 * mu_s;
  for (int k = 0; k <= per_side; ++k)
    grid.push_back(mu_s + 1e-9 * std::pow((mu_max - mu_s) / 1e-9, k / double(per_side)));
  std::vector<double> roots;
  auto f = [&](double mu) { return analytic_wall_velocity(c, mu) - V; };
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    double lo = grid[k], hi = grid[k + 1];
    if (lo < mu_s && hi > mu_s) continue;  // V is continuous across mu_s: no root is lost by skipping it
    double flo = f(lo), fhi = f(hi);
    if ((flo > 0) == (fhi > 0)) continue;
    for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi), fm = f(mid);
      if ((fm > 0) == (flo > 0))
        lo = mid, flo = fm;
      else
        hi = mid;
    }
    roots.push_back(0.5 * (lo + hi));
  }
  return roots;
}

void steady_rate_residual(const Column& c, double V, const double* u, double* f) {
  rate_residual(RateProblem{&c, V}, u, f);
}

std::vector<double> steady_rate_jacobian(const Column& c, double V, const double* u) {
  const long size = 3L * c.cells;
  std::vector<double> J(size * size, 0.0);
  rate_jacobian(RateProblem{&c, V}, u, [&](long row, long col, double v) { J[row * size + col] = v; });
  return J;
}

void steady_stress_residual(const Column& c, double mu, const double* g, double* f) {
  const StressProblem p = stress_problem(c, mu);
  stress_residual(p, g, f);
}

std::vector<double> steady_stress_jacobian(const Column& c, double mu, const double* g) {
  const long n = c.cells;
  const StressProblem p = stress_problem(c, mu);
  std::vector<double> J(n * n, 0.0);
  stress_jacobian(p, g, [&](long row, long col, double v) { J[row * n + col] = v; });
  return J;
}

SteadyProfile solve_steady_stress(const Column& c, double mu, const ModelSpec& spec,
                                  const std::vector<double>* initial) {
  SteadyProfile out;
  const int n = c.cells;
  if (c.kind == ModelKind::local) {  // g = g_loc everywhere: uniform shear
    fill_profile(out, c, mu, std::vector<double>(n, local_fluidity(c.law, mu, c.normal_stress)));
    out.status = SolveStatus::converged;
    return out;
  }
  Context ctx;
  StressProblem problem = stress_problem(c, mu);
  const double g_ref = fluidity_scale(c, mu);
  const double h = c.cell_width();
  Vector u = make_vector(n, ctx), uscale = make_vector(n, ctx), fscale = make_vector(n, ctx),
         constraints = make_vector(n, ctx);
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  for (int j = 0; j < n; ++j) {
    data(u)[j] = initial ? (*initial)[j] : std::max(g_loc, 1e-3 * g_ref);
    data(uscale)[j] = 1.0 / g_ref;
    data(fscale)[j] = 1.0 / (g_ref * (c.diffusivity() / (h * h) + cooperativity(mu, c.law.friction.mu_qs, 0.5) + 1e-3));
    data(constraints)[j] = 1.0;  // g >= 0
  }
  Newton k = make_newton(ctx, u, 1, spec, stress_callback, stress_jacobian_callback, &problem, &constraints);
  if (newton_solve(k, u, uscale, fscale, out, "steady SBC") && finite(data(u), n)) {
    fill_profile(out, c, mu, std::vector<double>(data(u), data(u) + n));
    out.status = SolveStatus::converged;
  }
  return out;
}

namespace {

SteadyProfile rate_attempt(const Column& c, double V, const ModelSpec& spec, const std::vector<double>& g0,
                           double mu0) {
  SteadyProfile out;
  const int n = c.cells;
  const long size = 3L * n;
  Context ctx;
  RateProblem problem{&c, V};
  const double h = c.cell_width();
  Vector u = make_vector(size, ctx), uscale = make_vector(size, ctx), fscale = make_vector(size, ctx),
         constraints = make_vector(size, ctx);
  const double g_ref = std::max(fluidity_scale(c, mu0), V / (mu0 * c.thickness));
  double w = 0.0;
  for (int j = 0; j < n; ++j) {
    w += h * mu0 * g0[j];
    data(u)[3 * j] = g0[j];
    data(u)[3 * j + 1] = mu0;
    data(u)[3 * j + 2] = w;
    data(uscale)[3 * j] = 1.0 / g_ref;
    data(uscale)[3 * j + 1] = 1.0 / mu0;
    data(uscale)[3 * j + 2] = 1.0;  // w is already divided by V in its residual rows
    data(fscale)[3 * j] = 1.0 / (g_ref * (c.diffusivity() / (h * h) + 0.1));
    data(fscale)[3 * j + 1] = 1.0;
    data(fscale)[3 * j + 2] = 1.0;
    data(constraints)[3 * j] = 1.0;      // g >= 0
    data(constraints)[3 * j + 1] = 2.0;  // mu > 0
    data(constraints)[3 * j + 2] = 0.0;
  }
  // Rescale w by V so the velocity chain is O(1).
  for (int j = 0; j < n; ++j) data(uscale)[3 * j + 2] = 1.0 / V;
  Newton k = make_newton(ctx, u, 3, spec, rate_callback, rate_jacobian_callback, &problem, &constraints);
  if (newton_solve(k, u, uscale, fscale, out, "steady RBC") && finite(data(u), size)) {
    std::vector<double> g(n);
    for (int j = 0; j < n; ++j) g[j] = data(u)[3 * j];
    fill_profile(out, c, data(u)[1], g);
    out.status = SolveStatus::converged;
  }
  return out;
}

}  // namespace

SteadyProfile solve_steady_rate(const Column& c, double V, const ModelSpec& spec) {
  const int n = c.cells;
  const double shear_rate = V / c.thickness;
  const double mu_local = local_friction(c.law, inertial_number_of(shear_rate, c.normal_stress));
  if (c.kind == ModelKind::local) {
    SteadyProfile out;
    const double mu = friction(c.law.friction, inertial_number_of(shear_rate, c.normal_stress));
    fill_profile(out, c, mu, std::vector<double>(n, shear_rate / mu));
    out.status = SolveStatus::converged;
    out.roots = 1;
    return out;
  }
  // Initial guess: the local friction with its uniform fluidity. Where the local law softens
  // at the mean rate (d mu_loc / dI < 0: uniform shear is linearly unstable) Newton would
  // still find the uniform, unstable state from there, so start instead from a band in the
  // middle carrying all of V.
  std::vector<double> g0(n, shear_rate / mu_local);
  const double I_mean = inertial_number_of(shear_rate, c.normal_stress);
  const bool softening = local_friction(c.law, 1.01 * I_mean) < local_friction(c.law, I_mean);
  if (c.kind == ModelKind::localizing && softening) {
    const double width = std::max(4.0 * c.amplitude, 0.1 * c.thickness);
    double total = 0.0;
    for (int j = 0; j < n; ++j) {
      const double s = (c.centre(j) - 0.5 * c.thickness) / width;
      g0[j] = std::exp(-s * s);
      total += g0[j] * c.cell_width() * mu_local;
    }
    for (auto& g : g0) g *= V / total;
  }
  SteadyProfile out = rate_attempt(c, V, spec, g0, mu_local);
  long iterations = out.iterations;
  if (out.status != SolveStatus::converged) {
    // Continuation from a faster, well-behaved state down to V by halving.
    double v = 16.0 * V;
    double mu = local_friction(c.law, inertial_number_of(v / c.thickness, c.normal_stress));
    std::vector<double> g(n, v / (c.thickness * mu));
    for (;; v = std::max(V, 0.5 * v)) {
      out = rate_attempt(c, v, spec, g, mu);
      iterations += out.iterations;
      if (out.status != SolveStatus::converged) break;
      g = out.fluidity;
      mu = out.friction;
      if (v == V) break;
    }
  }
  out.iterations = iterations;
  const bool closed_form = c.form == FluidityForm::kamrin_koval && c.bottom.kind == WallKind::dirichlet &&
                           c.top.kind == WallKind::dirichlet && c.bottom.fluidity == c.top.fluidity &&
                           !c.bottom.wall_friction && !c.top.wall_friction && !c.bottom.fluidity_ratio &&
                           !c.top.fluidity_ratio && c.law.barrier == 0.0 && c.law.sbc_shift == 0.0;
  if (closed_form) {
    out.branches = analytic_branches(c, V, friction(c.law.friction, 1.0));
    out.roots = static_cast<int>(out.branches.size());
  }
  if (out.status != SolveStatus::converged && c.bottom.kind == WallKind::dirichlet &&
      c.top.kind == WallKind::dirichlet && c.bottom.fluidity > 0.0 && c.top.fluidity > 0.0) {
    // No flowing state: the creeping branch below mu_s (walls feeding fluidity into a layer
    // below yield), from its closed-form root when known, else just below mu_s.
    const double mu_s = c.law.friction.mu_qs;
    const double mu0 = !out.branches.empty() && out.branches.front() < mu_s ? out.branches.front() : 0.99 * mu_s;
    std::vector<double> g(n);
    const double xi = cooperativity_length(c.amplitude, mu0, mu_s, c.alpha);
    double total = 0.0;
    for (int j = 0; j < n; ++j) {
      g[j] = std::cosh((c.centre(j) - 0.5 * c.thickness) / xi) / std::cosh(0.5 * c.thickness / xi);
      total += c.cell_width() * mu0 * g[j];
    }
    for (auto& gj : g) gj *= V / total;
    SteadyProfile creeping = rate_attempt(c, V, spec, g, mu0);
    creeping.iterations += iterations;
    if (creeping.status == SolveStatus::converged) {
      creeping.branches = out.branches;
      creeping.roots = out.roots;
      out = creeping;
    }
  }
  return out;
}

}  // namespace gouge::continuum
