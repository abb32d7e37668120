#include "continuum/transient_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "continuum/band_solver.hpp"
#include "continuum/dual.hpp"
#include "continuum/sundials_support.hpp"
#include "continuum/vector_pow.hpp"

namespace gouge::continuum {

const char* to_string(TransientState state) {
  switch (state) {
    case TransientState::steady:
      return "steady";
    case TransientState::stopped:
      return "stopped";
    case TransientState::transient:
      return "transient";
    case TransientState::failed:
      return "failed";
  }
  return "?";
}

namespace {

constexpr int fields = 4;  // unknowns per cell
// Their order, and the order of a cell's four residual rows, keep the iteration matrix in the
// narrowest band (3 below, 6 above the diagonal; v, mu, g, phi with rows in that order needed
// 7 and 5, twice the LU work).
constexpr int at_mu = 0, at_g = 1, at_phi = 2, at_v = 3;
constexpr int row_fluidity = 0, row_constitutive = 1, row_dilatancy = 2, row_momentum = 3;
constexpr int band_below = 3, band_above = 6;

struct Problem {
  const Column* column;
  TransientOptions options;
  double fluidity_time;  // t_g
  double solid;          // h0 (1 - phi0): solid height per cell
  double face_mass;      // rho * solid
  double g_floor;
  double ramp;  // t_ramp
  double gamma_phi;
  double velocity_scale;
  double rate_floor;
  // The scales the solve derives from the options (tolerances, initial state, output times).
  double t_inertial;  // d sqrt(rho / N)
  double phi0;        // initial porosity
  double mu_target;   // the friction the drive aims at
  double g_scale;     // the fluidity scale at that friction
  // Per-cell powers of the residual's vector path (residual below), reused from call to call.
  mutable std::vector<double> eq5_inverse, porosity_target;
};

template <class T>
T cell_height(const Problem& p, const T& phi) {
  return p.solid / (1.0 - phi);
}

double drive_velocity(const Problem& p, double t) { return p.options.wall_velocity * (1.0 - std::exp(-t / p.ramp)); }

/// What the four rows of cell j read: v, g, phi of the cell below; v, mu, g, phi of the cell
/// and their time derivatives; mu, g, phi of the cell above. Unknowns per cell j at fields j +
/// (0 v, 1 mu, 2 g, 3 phi).
template <class T>
struct CellStencil {
  T v_below, g_below, phi_below, v, mu, g, phi, mu_above, g_above, phi_above;
  T v_dot, g_dot, phi_dot;
};
constexpr int stencil_size = 10;  // the unknowns of y; their derivatives in y' share the slots of v, g, phi
constexpr int stencil_offset[stencil_size] = {at_v - fields,  at_g - fields, at_phi - fields, at_v, at_mu, at_g, at_phi,
                                              at_mu + fields, at_g + fields, at_phi + fields};
constexpr int slot_v = 3, slot_g = 5, slot_phi = 6;  // where the cell's own v, g, phi sit in the stencil

/// The powers of a cell's laws, computed for all cells at once (8 at a time) by residual:
/// Eq. 5's inverse at |mu| and Eq. 8's porosity at the cell's inertial number.
struct CellPowers {
  double eq5_inverse, porosity_target;
};

/// |gammadot| smoothed over 1e-9 of the inertial rate: the kink at rest otherwise stalls Newton
/// in cells that start or stop shearing.
template <class T>
T smoothed_speed(const Problem& p, const T& rate) {
  using std::sqrt;
  return sqrt(rate * rate + p.rate_floor * p.rate_floor);
}

/// S(g) of the fluidity row at the cell's friction, from its powers where residual gave them.
template <class T>
T cell_source(const Problem& p, const CellStencil<T>& s, const CellPowers* powers) {
  using std::abs;
  const Column& c = *p.column;
  const T mu = abs(s.mu);
  if constexpr (std::is_arithmetic_v<T>)
    if (powers && c.form == FluidityForm::kamrin_koval)
      return kamrin_koval_source(c.law, c.alpha, s.g, mu,
                                 local_fluidity_given(c.law, mu, powers->eq5_inverse, c.normal_stress));
  return fluidity_source(c.form, c.law, c.alpha, s.g, mu, c.normal_stress);
}

template <class T>
void cell_rows(const Problem& p, double t, int j, const CellStencil<T>& s, T* rj, const CellPowers* powers = nullptr) {
  using std::abs;
  using std::sqrt;
  const Column& c = *p.column;
  const int n = c.cells;
  const double N = c.normal_stress;
  const T h = cell_height(p, s.phi);
  const T rate = (s.v - s.v_below) / h;
  // Momentum at the face above cell j.
  if (!p.options.inertia) {
    const double mu_applied = p.options.shear_stress / N;
    rj[row_constitutive] = (s.v - s.v_below - h * mu_applied * (s.g + p.g_floor)) / p.velocity_scale;
    rj[row_momentum] = s.mu - mu_applied;
  } else if (j + 1 < n) {
    rj[row_momentum] = p.face_mass * s.v_dot - N * (s.mu_above - s.mu);
  } else if (p.options.drive == Drive::rate) {
    rj[row_momentum] = (s.v - drive_velocity(p, t)) / std::max(p.options.wall_velocity, 1e-300);
  } else {
    rj[row_momentum] = (p.options.wall_mass + 0.5 * p.face_mass) * s.v_dot - (p.options.shear_stress - N * s.mu);
  }
  // Constitutive (algebraic) row, in units of the shear rate.
  if (p.options.inertia) rj[row_constitutive] = rate - s.mu * (s.g + p.g_floor);
  // Fluidity dynamics with a finite-volume Laplacian on the material cells. Each wall reads the
  // friction of its own cell (inside the band).
  T flux_below, flux_above;
  if (j > 0)
    flux_below = (s.g - s.g_below) / (0.5 * (h + cell_height(p, s.phi_below)));
  else
    flux_below = (s.g - ghost_fluidity(resolve_wall(c.bottom, c.law, s.mu, N), s.g, value(h))) / h;
  if (j + 1 < n)
    flux_above = (s.g_above - s.g) / (0.5 * (h + cell_height(p, s.phi_above)));
  else
    flux_above = (ghost_fluidity(resolve_wall(c.top, c.law, s.mu, N), s.g, value(h)) - s.g) / h;
  const T lap = (flux_above - flux_below) / h;
  rj[row_fluidity] = p.fluidity_time * s.g_dot - (c.diffusivity() * lap - cell_source(p, s, powers));
  // Dilatancy.
  if (p.options.dilatancy) {
    const T speed = smoothed_speed(p, rate);
    const T target = powers ? T(powers->porosity_target) : porosity(c.law.dilatancy, inertial_number_of(speed, N));
    rj[row_dilatancy] = s.phi_dot - speed / p.gamma_phi * (target - s.phi);
  } else {
    rj[row_dilatancy] = s.phi_dot;
  }
}

CellStencil<double> cell_stencil(const double* u, const double* up, int j, int n) {
  CellStencil<double> s{};
  double* slot = &s.v_below;
  for (int k = 0; k < stencil_size; ++k) {
    const long at = static_cast<long>(fields) * j + stencil_offset[k];
    slot[k] = at >= 0 && at < static_cast<long>(fields) * n ? u[at] : 0.0;
  }
  if (j == 0) s.v_below = 0.0;  // the bottom wall is at rest
  s.v_dot = up[fields * j + at_v];
  s.g_dot = up[fields * j + at_g];
  s.phi_dot = up[fields * j + at_phi];
  return s;
}

/// Each cell's powers (CellPowers) over the whole column, through pow_each: the laws' own
/// std::pow values to pow_each's bound (a few 1e-16 relative for the I of a flowing cell), at
/// 1/7.5-1/11 of the cost (the powers were a fifth of a start-up).
void cell_powers(const Problem& p, const double* u) {
  const Column& c = *p.column;
  const int n = c.cells;
  const FrictionLaw& f = c.law.friction;
  const DilatancyLaw& d = c.law.dilatancy;
  std::vector<double>&inverse = p.eq5_inverse, &target = p.porosity_target;
  inverse.resize(n);
  target.resize(n);
  for (int j = 0; j < n; ++j) {
    const double mu = std::abs(u[fields * j + at_mu]);
    inverse[j] = mu > f.mu_qs ? (mu - f.mu_qs) / f.a : 1.0;  // as inertial_number_for (unused at or below mu_qs)
    const double v_below = j > 0 ? u[fields * (j - 1) + at_v] : 0.0;
    const double rate = (u[fields * j + at_v] - v_below) / cell_height(p, u[fields * j + at_phi]);
    target[j] = inertial_number_of(smoothed_speed(p, rate), c.normal_stress);
  }
  // Eq. 5's inverse enters only the Kamrin-Koval source (cell_source); the other form's law is
  // evaluated per cell.
  if (c.form == FluidityForm::kamrin_koval) pow_each(inverse.data(), 1.0 / f.b, inverse.data(), inverse.size());
  if (!p.options.dilatancy) return;
  pow_each(target.data(), d.b, target.data(), target.size());
  for (double& v : target) v = d.phi_qs + d.a * v;  // Eq. 8, as porosity()
}

[[gnu::flatten]] void residual(const Problem& p, double t, const double* u, const double* up, double* r) {
  const int n = p.column->cells;
  // The vector path where pow_each has one; elsewhere each cell's laws call std::pow.
  if (vector_pow_available()) {
    cell_powers(p, u);
    for (int j = 0; j < n; ++j) {
      const CellPowers powers{p.eq5_inverse[j], p.porosity_target[j]};
      cell_rows(p, t, j, cell_stencil(u, up, j, n), r + fields * j, &powers);
    }
  } else {
    for (int j = 0; j < n; ++j) cell_rows(p, t, j, cell_stencil(u, up, j, n), r + fields * j);
  }
  // Top wall travel.
  r[fields * n] = up[fields * n] - u[fields * (n - 1) + at_v];
}

/// The exact iteration matrix dF/dy + cj dF/dy', entry by entry through put(row, col, value).
// Flattened, as residual: every law, stencil and dual-number operation inlined into the loop
// over cells (together 1.2x the start-up; the dual rows went through memory otherwise).
template <class Put>
[[gnu::flatten]] void jacobian(const Problem& p, double t, double cj, const double* u, const double* up, Put&& put) {
  using D = Dual<stencil_size>;
  const int n = p.column->cells;
  for (int j = 0; j < n; ++j) {
    const CellStencil<double> v = cell_stencil(u, up, j, n);
    CellStencil<D> s;
    const double* from = &v.v_below;
    D* to = &s.v_below;
    for (int k = 0; k < stencil_size; ++k) to[k] = D::seed(from[k], k);
    // y' enters F only through v', g', phi' of the cell: seeded cj in the slots of v, g, phi.
    s.v_dot = D::seed(v.v_dot, slot_v, cj);
    s.g_dot = D::seed(v.g_dot, slot_g, cj);
    s.phi_dot = D::seed(v.phi_dot, slot_phi, cj);
    D rows[fields];
    cell_rows(p, t, j, s, rows);
    for (int r = 0; r < fields; ++r)
      for (int k = 0; k < stencil_size; ++k) {
        const long col = static_cast<long>(fields) * j + stencil_offset[k];
        if (col >= 0 && col < static_cast<long>(fields) * n && rows[r].d[k] != 0.0)
          put(static_cast<long>(fields) * j + r, col, rows[r].d[k]);
      }
  }
  const long last = static_cast<long>(fields) * n;
  put(last, last, cj);
  put(last, last - fields + at_v, -1.0);
}

int residual_callback(double t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
  const auto* p = static_cast<const Problem*>(user);
  const double* u = N_VGetArrayPointer(y);
  const int n = p->column->cells;
  for (int j = 0; j < n; ++j)
    if (!(u[fields * j + at_phi] < 0.99) || !std::isfinite(u[fields * j + at_v]))
      return 1;  // retry with a smaller step
  residual(*p, t, u, N_VGetArrayPointer(yp), N_VGetArrayPointer(r));
  return 0;
}

int jacobian_callback(double t, double cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
  jacobian(*static_cast<const Problem*>(user), t, cj, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
           [J](long row, long col, double v) { SM_ELEMENT_B(J, row, col) = v; });
  return 0;
}

Problem make_problem(const Column& c, const ModelSpec& spec, const TransientOptions& o) {
  const double N = c.normal_stress;
  const double t_inertial = std::sqrt(units::grain_density / N);
  const double phi0 = o.initial_porosity >= 0 ? o.initial_porosity : c.law.dilatancy.phi_qs;
  const double mu_target = o.drive == Drive::stress
                               ? o.shear_stress / N
                               : friction(c.law.friction, inertial_number_of(o.wall_velocity / c.thickness, N));
  const double g_scale = fluidity_scale(c, mu_target);
  return Problem{&c,
                 o,
                 spec.fluidity_time * t_inertial,
                 c.cell_width() * (1.0 - phi0),
                 units::grain_density * c.cell_width() * (1.0 - phi0),
                 1e-12 * g_scale,
                 o.ramp_time * t_inertial,
                 spec.dilatancy_strain,
                 std::sqrt(N / units::grain_density),
                 1e-9 * std::sqrt(N / units::grain_density),
                 t_inertial,
                 phi0,
                 mu_target,
                 g_scale,
                 {},
                 {}};
}

}  // namespace

long transient_size(const Column& c) { return static_cast<long>(fields) * c.cells + 1; }

void transient_residual(const Column& c, const ModelSpec& spec, const TransientOptions& o, double t, const double* y,
                        const double* yp, double* r) {
  residual(make_problem(c, spec, o), t, y, yp, r);
}

std::vector<double> transient_jacobian(const Column& c, const ModelSpec& spec, const TransientOptions& o, double t,
                                       double cj, const double* y, const double* yp) {
  const long size = transient_size(c);
  std::vector<double> J(size * size, 0.0);
  jacobian(make_problem(c, spec, o), t, cj, y, yp, [&](long row, long col, double v) { J[row * size + col] = v; });
  return J;
}

double band_fraction(const std::vector<double>& rate, double mean_rate) {
  if (rate.empty()) return 0.0;
  std::size_t fast = 0;
  for (double r : rate) fast += std::abs(r) > mean_rate;
  return static_cast<double>(fast) / static_cast<double>(rate.size());
}

double band_edge_width(const std::vector<double>& y, const std::vector<double>& r) {
  if (r.size() < 3) return 0.0;
  const std::size_t peak = static_cast<std::size_t>(std::max_element(r.begin(), r.end()) - r.begin());
  const double top = r[peak];
  if (!(top > 0)) return 0.0;
  const int dir = peak > r.size() / 2 ? -1 : 1;  // toward the larger static zone
  auto crossing = [&](double level) {
    for (long k = static_cast<long>(peak); k >= 0 && k < static_cast<long>(r.size()); k += dir)
      if (r[k] < level * top) {
        const long inner = k - dir;
        const double f = (level * top - r[k]) / (r[inner] - r[k]);
        return y[k] + f * (y[inner] - y[k]);
      }
    return dir > 0 ? y.back() : y.front();
  };
  return std::abs(crossing(0.9) - crossing(0.1));
}

BandMeasure narrowest_window(const std::vector<double>& y, const std::vector<double>& rate, double h, double share) {
  BandMeasure out;
  const std::size_t n = rate.size();
  double total = 0.0;
  for (double r : rate) total += std::abs(r) * h;
  if (total <= 0.0 || n == 0) return out;
  // Two pointers over cells: smallest [a, b] with sum >= share * total.
  double best = 1e300, sum = 0.0;
  std::size_t a = 0;
  for (std::size_t b = 0; b < n; ++b) {
    sum += std::abs(rate[b]) * h;
    while (a <= b && sum - std::abs(rate[a]) * h >= share * total) sum -= std::abs(rate[a++]) * h;
    if (sum >= share * total) {
      // Fractional trimming of the end cells makes the width continuous.
      const double excess = (sum - share * total) / (std::abs(rate[a]) * h + 1e-300);
      const double width = (static_cast<double>(b - a + 1) - std::min(1.0, excess)) * h;
      if (width < best) {
        best = width;
        out.centre = 0.5 * (y[a] + y[b]);
      }
    }
  }
  out.width = best;
  return out;
}

namespace {

/// The DAE's vectors: the state at rest (fluidity g0, porosity phi0), which unknowns are
/// differential, each unknown's absolute tolerance (its scale times the model's), g >= 0.
struct TransientVectors {
  Vector y, yp, id, atol, constraints;
};

TransientVectors initial_vectors(const Problem& p, const ModelSpec& spec, SUNContext ctx) {
  const Column& c = *p.column;
  const TransientOptions& o = p.options;
  const int n = c.cells;
  const long size = static_cast<long>(fields) * n + 1;
  TransientVectors v{make_vector(size, ctx), make_vector(size, ctx), make_vector(size, ctx), make_vector(size, ctx),
                     make_vector(size, ctx)};
  const double v_scale =
      o.drive == Drive::rate ? o.wall_velocity : std::max(1e-8, p.mu_target * p.g_scale * c.thickness);
  const double g0 = o.initial_fluidity > 0 ? o.initial_fluidity : 1e-3 * p.g_scale;
  for (int j = 0; j < n; ++j) {
    double* x = data(v.y) + fields * j;
    x[at_v] = 0.0;
    x[at_mu] = 0.0;
    x[at_g] = g0;
    x[at_phi] = p.phi0;
    double* i = data(v.id) + fields * j;
    i[at_v] = ((j + 1 == n && o.drive == Drive::rate) || !o.inertia) ? 0.0 : 1.0;
    i[at_mu] = 0.0;
    i[at_g] = 1.0;
    i[at_phi] = 1.0;
    double* a = data(v.atol) + fields * j;
    a[at_v] = spec.absolute_tolerance * v_scale;
    a[at_mu] = spec.absolute_tolerance;
    a[at_g] = spec.absolute_tolerance * p.g_scale;
    a[at_phi] = spec.absolute_tolerance;
    double* k = data(v.constraints) + fields * j;
    k[at_v] = 0.0;
    k[at_mu] = 0.0;
    k[at_g] = 1.0;  // g >= 0
    k[at_phi] = 0.0;
  }
  data(v.y)[size - 1] = 0.0;
  data(v.id)[size - 1] = 1.0;
  data(v.atol)[size - 1] = spec.absolute_tolerance * c.thickness;
  data(v.constraints)[size - 1] = 0.0;
  N_VConst(0.0, v.yp.get());
  return v;
}

/// One output of the series: time, strain, top velocity and friction, thickness, the porosity
/// (excluding 6 d at each wall) and the centre-of-mass velocity, and the velocity frame.
void record_output(const Problem& p, const double* u, double t, TransientResult& out) {
  const Column& c = *p.column;
  const int n = c.cells;
  const long size = static_cast<long>(fields) * n + 1;
  double height = 0, mass = 0, momentum = 0, phi_sum = 0, phi_height = 0;
  std::vector<double> v_centre(n);
  double v_below = 0;
  for (int j = 0; j < n; ++j) {
    const double phi = u[fields * j + at_phi], h = cell_height(p, phi);
    v_centre[j] = 0.5 * (v_below + u[fields * j + at_v]);
    v_below = u[fields * j + at_v];
    mass += p.solid;
    momentum += p.solid * v_centre[j];
    height += h;
    phi_sum += phi * h;
    phi_height += h;
  }
  double ex_sum = 0, ex_h = 0, yb = 0;
  for (int j = 0; j < n; ++j) {
    const double phi = u[fields * j + at_phi], h = cell_height(p, phi);
    if (yb + 0.5 * h >= 6.0 && yb + 0.5 * h <= height - 6.0) {
      ex_sum += phi * h;
      ex_h += h;
    }
    yb += h;
  }
  out.time.push_back(t);
  out.strain.push_back(u[size - 1] / c.thickness);
  out.top_velocity_x.push_back(u[fields * (n - 1) + at_v]);
  out.thickness.push_back(height);
  out.friction_boundary.push_back(u[fields * (n - 1) + at_mu]);
  out.porosity.push_back(ex_h > 0 ? ex_sum / ex_h : phi_sum / phi_height);
  out.com_velocity_x.push_back(momentum / mass);
  out.velocity_frames.push_back(std::move(v_centre));
}

/// The last state as a profile on the material cells (each cell's height from its porosity).
void final_profile(const Problem& p, const double* u, TransientResult& out) {
  const Column& c = *p.column;
  const int n = c.cells;
  SteadyProfile& f = out.final_profile;
  f.status = out.state == TransientState::failed      ? SolveStatus::failed
             : out.state == TransientState::transient ? SolveStatus::unsteady
                                                      : SolveStatus::converged;
  if (f.status == SolveStatus::unsteady)
    f.message = "transient: not steady by the end strain (model.end_strain); the last profile is kept";
  f.normal_stress = c.normal_stress;
  f.friction = u[fields * (n - 1) + at_mu];
  double base = 0, v_below = 0;
  for (int j = 0; j < n; ++j) {
    const double phi = u[fields * j + at_phi], h = cell_height(p, phi);
    f.y.push_back(base + 0.5 * h);
    base += h;
    f.velocity.push_back(0.5 * (v_below + u[fields * j + at_v]));
    f.shear_rate.push_back((u[fields * j + at_v] - v_below) / h);
    v_below = u[fields * j + at_v];
    f.fluidity.push_back(u[fields * j + at_g]);
    f.porosity.push_back(phi);
  }
  f.thickness = base;
  f.wall_velocity = u[fields * (n - 1) + at_v];
  f.inertial_number = units::inertial_number(f.wall_velocity, base, c.normal_stress);
}

/// IDA with its memory, the band matrix and gouge's band solver, set up on the problem: the
/// vectors' tolerances, differential ids and constraints, the exact Jacobian when asked for.
struct Ida {
  IdaMemory mem;
  Matrix matrix;
  LinearSolver solver;
};

Ida start_ida(Problem& p, const ModelSpec& spec, TransientVectors& v, SUNContext ctx) {
  const long size = transient_size(*p.column);
  Ida ida{IdaMemory(IDACreate(ctx)), Matrix(new_band_matrix(size, band_above, band_below, ctx)),
          LinearSolver(new_band_solver(size, ctx))};
  void* mem = ida.mem.get();
  if (!mem) throw SolverError("IDACreate", -1);
  check(IDASetErrHandlerFn(
            mem, [](int, const char*, const char*, char*, void*) {}, nullptr),
        "IDASetErrHandlerFn");
  check(IDAInit(mem, residual_callback, 0.0, v.y.get(), v.yp.get()), "IDAInit");
  check(IDASVtolerances(mem, spec.relative_tolerance, v.atol.get()), "IDASVtolerances");
  check(IDASetUserData(mem, &p), "IDASetUserData");
  check(IDASetId(mem, v.id.get()), "IDASetId");
  // Index-1 DAE: keep the algebraic friction out of the local error test (it follows the
  // differential variables exactly); this halves the steps with the same answers.
  check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
  check(IDASetConstraints(mem, v.constraints.get()), "IDASetConstraints");
  check(IDASetMaxNumSteps(mem, 200000), "IDASetMaxNumSteps");
  check(IDASetLinearSolver(mem, ida.solver.get(), ida.matrix.get()), "IDASetLinearSolver");
  if (spec.exact_jacobian) check(IDASetJacFn(mem, jacobian_callback), "IDASetJacFn");
  return ida;
}

/// The state at an output: steady when the velocities change by less than the tolerance per
/// output, after the ramp; stopped (SBC) when the top wall is slower than 1e-9 of the inertial
/// velocity; else transient. `previous` (the last output's state) is updated.
TransientState output_state(const Problem& p, const double* u, std::vector<double>& previous, double t) {
  const Column& c = *p.column;
  const int n = c.cells;
  double change = 0, norm = 0;
  for (int j = 0; j < n; ++j) {
    change = std::max(change, std::abs(u[fields * j + at_v] - previous[fields * j + at_v]));
    norm = std::max(norm, std::abs(u[fields * j + at_v]));
  }
  previous.assign(u, u + previous.size());
  const double inertial_velocity = std::sqrt(c.normal_stress / units::grain_density);
  if (p.options.drive == Drive::stress && t > 10 * p.fluidity_time &&
      std::abs(u[fields * (n - 1) + at_v]) < 1e-9 * inertial_velocity)
    return TransientState::stopped;
  if (t > 3 * p.ramp && norm > 0 && change <= p.options.steady_tolerance * norm) return TransientState::steady;
  return TransientState::transient;
}

/// IDA's counters over the run (TransientResult's steps, residuals, Jacobians, failures).
void read_counters(void* mem, TransientResult& out) {
  long steps = 0;
  IDAGetNumSteps(mem, &steps);
  out.steps = steps;
  IDAGetNumResEvals(mem, &out.residuals);
  IDAGetNumJacEvals(mem, &out.jacobians);
  IDAGetNumErrTestFails(mem, &out.error_test_failures);
  IDAGetNumNonlinSolvConvFails(mem, &out.convergence_failures);
}

}  // namespace

TransientResult solve_transient(const Column& c, const ModelSpec& spec, const TransientOptions& o) {
  TransientResult out;
  if (!o.inertia && o.drive != Drive::stress)
    throw std::invalid_argument("transient: quasistatic momentum (no inertia) needs a stress drive");
  Problem p = make_problem(c, spec, o);
  Context ctx;
  TransientVectors v = initial_vectors(p, spec, ctx);
  Vector &y = v.y, &yp = v.yp;
  const Ida ida = start_ida(p, spec, v, ctx);
  void* mem = ida.mem.get();
  const double t_first = 1e-2 * p.t_inertial;
  int flag = IDACalcIC(mem, IDA_YA_YDP_INIT, t_first);
  if (flag < 0) {
    out.flag = flag;
    out.message = "IDACalcIC returned SUNDIALS flag " + std::to_string(flag) + " at t = 0";
    return out;
  }
  double t_end = o.max_time;
  if (t_end <= 0)
    t_end = o.drive == Drive::rate ? spec.end_strain * c.thickness / o.wall_velocity + p.ramp : 1e6 * p.t_inertial;
  record_output(p, data(y), 0.0, out);
  out.state = TransientState::transient;
  std::vector<double> previous(data(y), data(y) + transient_size(c));
  const double factor = std::pow(10.0, 1.0 / o.outputs_per_decade);
  for (double t_out = t_first;; t_out *= factor) {
    double t_reached = 0;
    flag = IDASolve(mem, std::min(t_out, t_end), &t_reached, y.get(), yp.get(), IDA_NORMAL);
    if (flag < 0) {
      out.flag = flag;
      out.state = TransientState::failed;
      out.message = "IDASolve returned SUNDIALS flag " + std::to_string(flag) + " at t = " + std::to_string(t_reached);
      break;
    }
    record_output(p, data(y), t_reached, out);
    out.state = output_state(p, data(y), previous, t_reached);
    if (out.state != TransientState::transient) break;
    if (o.drive == Drive::rate && out.strain.back() >= spec.end_strain) break;
    if (t_reached >= t_end) break;
  }
  read_counters(mem, out);
  final_profile(p, data(y), out);
  return out;
}

}  // namespace gouge::continuum
