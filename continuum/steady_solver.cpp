#include "continuum/steady_solver.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/bordered_tridiagonal.hpp"
#include "continuum/dual.hpp"
#include "continuum/newton.hpp"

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
  const Column& c = *p.column;
  const int n = c.cells;
  if (c.form != FluidityForm::kamrin_koval || n < 3) {
    for (int j = 0; j < n; ++j) f[j] = stress_row(p, j, j > 0 ? g[j - 1] : 0.0, g[j], j + 1 < n ? g[j + 1] : 0.0);
    return;
  }
  // The wall rows through stress_row, the interior as its kamrin_koval branch, term for term.
  f[0] = stress_row(p, 0, 0.0, g[0], g[1]);
  const double h = c.cell_width(), diffusivity = c.diffusivity(), h2 = h * h;
  const double coop = p.cooperativity, g_loc = p.local_fluidity;
  for (int j = 1; j + 1 < n; ++j) f[j] = diffusivity * (g[j - 1] - 2.0 * g[j] + g[j + 1]) / h2 - coop * (g[j] - g_loc);
  f[n - 1] = stress_row(p, n - 1, g[n - 2], g[n - 1], 0.0);
}

/// The exact tridiagonal Jacobian, row j from g_{j-1}, g_j, g_{j+1} seeded.
template <class Put>
[[gnu::flatten]] void stress_jacobian(const StressProblem& p, const double* g, Put&& put) {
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

[[gnu::flatten]] int stress_tridiagonal_callback(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  using D = Dual<3>;
  const auto& p = *static_cast<const StressProblem*>(user);
  const int n = p.column->cells;
  const double* g = N_VGetArrayPointer(u);
  BorderedTridiagonal& t = bordered_tridiagonal(J);
  auto put_row = [&](int j, const D& row) {
    t.lower[j] = j > 0 ? row.d[0] : 0.0;
    t.diagonal[j] = row.d[1];
    t.upper[j] = j + 1 < n ? row.d[2] : 0.0;
  };
  auto row_at = [&](int j) {
    return stress_row(p, j, D::seed(j > 0 ? g[j - 1] : 0.0, 0), D::seed(g[j], 1),
                      D::seed(j + 1 < n ? g[j + 1] : 0.0, 2));
  };
  if (p.column->form != FluidityForm::kamrin_koval || n < 3) {
    for (int j = 0; j < n; ++j) put_row(j, row_at(j));
    return 0;
  }
  // kamrin_koval at fixed mu: every interior row is the same linear function of its stencil.
  put_row(0, row_at(0));
  const D interior = row_at(1);
  for (int j = 1; j + 1 < n; ++j) {
    t.lower[j] = interior.d[0];
    t.diagonal[j] = interior.d[1];
    t.upper[j] = interior.d[2];
  }
  put_row(n - 1, row_at(n - 1));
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

// ---- RBC bordered: unknowns (g_0 .. g_{n-1}, mu), the same discrete equations as the
// interleaved form (the w chain summed: h mu sum_j g_j = V). What depends on mu alone (the
// walls' values; for kamrin_koval the cooperativity and g_loc) is computed once per
// evaluation, not once per cell.

template <class T>
struct RateCoefficients {
  T mu, cooperativity, local_fluidity;
  BasicWallValue<T> bottom, top;
};

template <class T>
RateCoefficients<T> rate_coefficients(const Column& c, const T& mu) {
  using std::abs;
  RateCoefficients<T> k{mu, T(0.0), T(0.0), resolve_wall(c.bottom, c.law, mu, c.normal_stress),
                        resolve_wall(c.top, c.law, mu, c.normal_stress)};
  if (c.form == FluidityForm::kamrin_koval) {
    const T m = abs(mu);
    k.cooperativity = cooperativity(m, c.law.friction.mu_qs, c.alpha);
    k.local_fluidity = local_fluidity(c.law, m, c.normal_stress);
  }
  return k;
}

/// Fluidity row j of the bordered RBC residual (rate_rows' first row, term for term).
template <class T>
T bordered_rate_row(const Column& c, const RateCoefficients<T>& k, int j, const T& below, const T& g, const T& above) {
  const double h = c.cell_width();
  const T lo = j > 0 ? below : ghost_fluidity(k.bottom, g, h);
  const T hi = j + 1 < c.cells ? above : ghost_fluidity(k.top, g, h);
  if (c.form == FluidityForm::kamrin_koval)
    return c.diffusivity() * (lo - 2.0 * g + hi) / (h * h) - k.cooperativity * (g - k.local_fluidity);
  return fluidity_residual(c, lo, g, hi, k.mu);
}

int bordered_rate_callback(N_Vector u, N_Vector f, void* user) {
  const auto* p = static_cast<const RateProblem*>(user);
  const Column& c = *p->column;
  const int n = c.cells;
  const double* x = N_VGetArrayPointer(u);
  double* out = N_VGetArrayPointer(f);
  const double mu = x[n];
  if (!(mu > 0.0)) return 1;  // recoverable: friction must stay positive
  const RateCoefficients<double> k = rate_coefficients(c, mu);
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    out[j] = bordered_rate_row(c, k, j, j > 0 ? x[j - 1] : 0.0, x[j], j + 1 < n ? x[j + 1] : 0.0);
    total += x[j];
  }
  const double V = p->wall_velocity;
  out[n] = (c.cell_width() * mu * total - V) / V;
  return 0;
}

[[gnu::flatten]] int bordered_rate_jacobian_callback(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector,
                                                     N_Vector) {
  using D = Dual<4>;
  const auto* p = static_cast<const RateProblem*>(user);
  const Column& c = *p->column;
  const int n = c.cells;
  const double* x = N_VGetArrayPointer(u);
  BorderedTridiagonal& t = bordered_tridiagonal(J);
  const double mu = x[n];
  const RateCoefficients<D> k = rate_coefficients(c, D::seed(mu, 3));
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const D row = bordered_rate_row(c, k, j, D::seed(j > 0 ? x[j - 1] : 0.0, 0), D::seed(x[j], 1),
                                    D::seed(j + 1 < n ? x[j + 1] : 0.0, 2));
    t.lower[j] = j > 0 ? row.d[0] : 0.0;
    t.diagonal[j] = row.d[1];
    t.upper[j] = j + 1 < n ? row.d[2] : 0.0;
    t.column[j] = row.d[3];
    total += x[j];
  }
  const double V = p->wall_velocity, h = c.cell_width();
  for (int j = 0; j < n; ++j) t.row[j] = h * mu / V;
  t.corner = h * total / V;
  return 0;
}

void fill_profile(SteadyProfile& out, const Column& c, double mu, const std::vector<double>& g, bool porosity = true) {
  const int n = c.cells;
  const double h = c.cell_width();
  out.friction = mu;
  out.thickness = c.thickness;
  out.normal_stress = c.normal_stress;
  out.cell_width = h;
  out.y.resize(n);
  out.fluidity = g;
  out.shear_rate.resize(n);
  out.velocity.resize(n);
  out.porosity.resize(porosity ? n : 0);
  // Loops of their own, so that all but the velocity's running sum vectorise.
  for (int j = 0; j < n; ++j) out.y[j] = c.centre(j);
  for (int j = 0; j < n; ++j) out.shear_rate[j] = mu * g[j];
  double face = 0.0;
  for (int j = 0; j < n; ++j) {
    out.velocity[j] = face + 0.5 * h * out.shear_rate[j];
    face += h * out.shear_rate[j];
  }
  if (porosity) {
    // Each cell's I = |rate| / sqrt(N / rho) (inertial_number_of), by the reciprocal: within an
    // ulp of the quotient, below the error of Eq. 8's vector power that follows.
    const double per_rate = 1.0 / std::sqrt(c.normal_stress / units::grain_density);
    for (int j = 0; j < n; ++j) out.porosity[j] = std::abs(out.shear_rate[j]) * per_rate;
    porosity_profile(c.law.dilatancy, out.porosity);  // Eq. 8 of every cell's I, in place
  }
  out.wall_velocity = face;
  out.inertial_number = units::inertial_number(face, c.thickness, c.normal_stress);
}

/// The workspace slots of thread_newton_workspace, one per residual function and stepping (a
/// KINSOL memory keeps one stepping: switching the strategy or dropping the constraints between
/// calls on the same memory crashed Debian's KINSOL 6.4.1).
enum WorkspaceSlot { stress_slot, stress_affine_slot, rate_bordered_slot, rate_band_slot };

/// Records a Newton's outcome in the profile (iterations add up over attempts).
bool record(const NewtonOutcome& o, SteadyProfile& out) {
  out.iterations += o.iterations;
  out.flag = o.flag;
  out.residual_norm = o.residual_norm;
  if (!o.converged) out.message = o.message;
  return o.converged;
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
  // Grid: logarithmic in |mu - mu_s| on both sides (the structure is near mu_s), from 1e-9. It
  // depends on mu_s and mu_max alone: kept per thread for the next scan with the same two (402
  // powers, a sixth of a scan).
  thread_local double grid_mu_s = NAN, grid_mu_max = NAN;
  thread_local std::vector<double> grid;
  if (!(grid_mu_s == mu_s && grid_mu_max == mu_max)) {
    grid.clear();
    constexpr int per_side = 200;
    for (int k = per_side; k >= 0; --k) grid.push_back(mu_s - 1e-9 * std::pow(mu_s / 1e-9, k / double(per_side)));
    grid.front() = 1e-6 * mu_s;
    for (int k = 0; k <= per_side; ++k)
      grid.push_back(mu_s + 1e-9 * std::pow((mu_max - mu_s) / 1e-9, k / double(per_side)));
    grid_mu_s = mu_s;
    grid_mu_max = mu_max;
  }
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

SteadyProfile solve_steady_stress(const Column& c, double mu, const ModelSpec& spec, const std::vector<double>* initial,
                                  const SteadyOutputs& outputs) {
  SteadyProfile out;
  const int n = c.cells;
  if (c.kind == ModelKind::local) {  // g = g_loc everywhere: uniform shear
    fill_profile(out, c, mu, std::vector<double>(n, local_fluidity(c.law, mu, c.normal_stress)), outputs.porosity);
    out.status = SolveStatus::converged;
    return out;
  }
  StressProblem problem = stress_problem(c, mu);
  const double g_ref = fluidity_scale(c, mu);
  const double h = c.cell_width();
  // Exact Jacobian: gouge's tridiagonal solver; difference quotients need SUNDIALS's band
  // (and no Jacobian function).
  const NewtonAlgebra algebra = spec.exact_jacobian ? NewtonAlgebra::tridiagonal : NewtonAlgebra::band;
  // Kamrin-Koval rows at fixed mu are affine in g, and their matrix (-A^2 lap + |mu - mu_s|^2a,
  // an M-matrix with the walls' ghosts) keeps g >= 0 for g_loc, g_w >= 0: one full Newton
  // step, no line search or constraint test needed (1.2x at 1024 cells, the same numbers).
  const NewtonStepping stepping = c.form == FluidityForm::kamrin_koval && problem.cooperativity > 0.0
                                      ? NewtonStepping::affine
                                      : NewtonStepping::line_search;
  NewtonWorkspace& w = thread_newton_workspace(stepping == NewtonStepping::affine ? stress_affine_slot : stress_slot, n,
                                               algebra, 1, spec.exact_jacobian, stress_callback,
                                               spec.exact_jacobian ? stress_tridiagonal_callback : nullptr);
  double *u = data(w.u), *uscale = data(w.uscale), *fscale = data(w.fscale), *constraints = data(w.constraints);
  const double g_loc = local_fluidity(c.law, mu, c.normal_stress);
  const double row_scale =
      1.0 / (g_ref * (c.diffusivity() / (h * h) + cooperativity(mu, c.law.friction.mu_qs, 0.5) + 1e-3));
  for (int j = 0; j < n; ++j) {
    u[j] = initial ? (*initial)[j] : std::max(g_loc, 1e-3 * g_ref);
    uscale[j] = 1.0 / g_ref;
    fscale[j] = row_scale;
    constraints[j] = 1.0;  // g >= 0
  }
  if (record(newton_solve(w, spec, &problem, "steady SBC", stepping), out) && finite(u, n)) {
    fill_profile(out, c, mu, std::vector<double>(u, u + n), outputs.porosity);
    out.status = SolveStatus::converged;
  }
  return out;
}

namespace {

/// One Newton on the interleaved (g_j, mu_j, w_j) form with SUNDIALS's band solver (any
/// Jacobian: the difference-quotient reference, and the fallback of the bordered form).
SteadyProfile rate_attempt_band(const Column& c, double V, const ModelSpec& spec, const std::vector<double>& g0,
                                double mu0, bool porosity) {
  SteadyProfile out;
  const int n = c.cells;
  const long size = 3L * n;
  RateProblem problem{&c, V};
  const double h = c.cell_width();
  NewtonWorkspace& ws = thread_newton_workspace(rate_band_slot, size, NewtonAlgebra::band, 3, spec.exact_jacobian,
                                                rate_callback, rate_jacobian_callback);
  double *u = data(ws.u), *uscale = data(ws.uscale), *fscale = data(ws.fscale), *constraints = data(ws.constraints);
  const double g_ref = std::max(fluidity_scale(c, mu0), V / (mu0 * c.thickness));
  double w = 0.0;
  for (int j = 0; j < n; ++j) {
    w += h * mu0 * g0[j];
    u[3 * j] = g0[j];
    u[3 * j + 1] = mu0;
    u[3 * j + 2] = w;
    uscale[3 * j] = 1.0 / g_ref;
    uscale[3 * j + 1] = 1.0 / mu0;
    uscale[3 * j + 2] = 1.0 / V;  // w is O(V): its rows are divided by V
    fscale[3 * j] = 1.0 / (g_ref * (c.diffusivity() / (h * h) + 0.1));
    fscale[3 * j + 1] = 1.0;
    fscale[3 * j + 2] = 1.0;
    constraints[3 * j] = 1.0;      // g >= 0
    constraints[3 * j + 1] = 2.0;  // mu > 0
    constraints[3 * j + 2] = 0.0;
  }
  if (record(newton_solve(ws, spec, &problem, "steady RBC"), out) && finite(u, size)) {
    std::vector<double> g(n);
    for (int j = 0; j < n; ++j) g[j] = u[3 * j];
    fill_profile(out, c, u[1], g, porosity);
    out.status = SolveStatus::converged;
  }
  return out;
}

/// One Newton on the bordered (g_0 .. g_{n-1}, mu) form with gouge's bordered tridiagonal
/// solver; where it fails (a singular fluidity block), the band form from the same start.
SteadyProfile rate_attempt(const Column& c, double V, const ModelSpec& spec, const std::vector<double>& g0, double mu0,
                           bool porosity) {
  if (!spec.exact_jacobian) return rate_attempt_band(c, V, spec, g0, mu0, porosity);
  SteadyProfile out;
  const int n = c.cells;
  RateProblem problem{&c, V};
  const double h = c.cell_width();
  NewtonWorkspace& ws = thread_newton_workspace(rate_bordered_slot, n + 1L, NewtonAlgebra::bordered_tridiagonal, 0,
                                                true, bordered_rate_callback, bordered_rate_jacobian_callback);
  double *u = data(ws.u), *uscale = data(ws.uscale), *fscale = data(ws.fscale), *constraints = data(ws.constraints);
  const double g_ref = std::max(fluidity_scale(c, mu0), V / (mu0 * c.thickness));
  for (int j = 0; j < n; ++j) {
    u[j] = g0[j];
    uscale[j] = 1.0 / g_ref;
    fscale[j] = 1.0 / (g_ref * (c.diffusivity() / (h * h) + 0.1));
    constraints[j] = 1.0;  // g >= 0
  }
  u[n] = mu0;
  uscale[n] = 1.0 / mu0;
  fscale[n] = 1.0;
  constraints[n] = 2.0;  // mu > 0
  if (record(newton_solve(ws, spec, &problem, "steady RBC"), out) && finite(u, n + 1L)) {
    fill_profile(out, c, u[n], std::vector<double>(u, u + n), porosity);
    out.status = SolveStatus::converged;
    return out;
  }
  SteadyProfile band = rate_attempt_band(c, V, spec, g0, mu0, porosity);
  band.iterations += out.iterations;
  return band;
}

}  // namespace

SteadyProfile solve_steady_rate(const Column& c, double V, const ModelSpec& spec, const SteadyOutputs& outputs) {
  const int n = c.cells;
  const double shear_rate = V / c.thickness;
  const double mu_local = local_friction(c.law, inertial_number_of(shear_rate, c.normal_stress));
  if (c.kind == ModelKind::local) {
    SteadyProfile out;
    const double mu = friction(c.law.friction, inertial_number_of(shear_rate, c.normal_stress));
    fill_profile(out, c, mu, std::vector<double>(n, shear_rate / mu), outputs.porosity);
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
  SteadyProfile out = rate_attempt(c, V, spec, g0, mu_local, outputs.porosity);
  long iterations = out.iterations;
  if (out.status != SolveStatus::converged) {
    // Continuation from a faster, well-behaved state down to V by halving.
    double v = 16.0 * V;
    double mu = local_friction(c.law, inertial_number_of(v / c.thickness, c.normal_stress));
    std::vector<double> g(n, v / (c.thickness * mu));
    for (;; v = std::max(V, 0.5 * v)) {
      out = rate_attempt(c, v, spec, g, mu, outputs.porosity);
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
  const bool flowing = out.status == SolveStatus::converged;
  if (closed_form && (outputs.branches || !flowing)) {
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
    SteadyProfile creeping = rate_attempt(c, V, spec, g, mu0, outputs.porosity);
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
