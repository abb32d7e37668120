#include "continuum/bordered_tridiagonal.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace gouge::continuum {

BorderedTridiagonal::BorderedTridiagonal(long size, bool with_border)
    : n(size), bordered(with_border), lower(size), diagonal(size), upper(size), column(size), row(size) {}

void BorderedTridiagonal::zero() {
  std::fill(lower.begin(), lower.end(), 0.0);
  std::fill(diagonal.begin(), diagonal.end(), 0.0);
  std::fill(upper.begin(), upper.end(), 0.0);
  if (bordered) {  // unread without the border
    std::fill(column.begin(), column.end(), 0.0);
    std::fill(row.begin(), row.end(), 0.0);
  }
  corner = 0.0;
}

void BorderedTridiagonal::multiply(const double* x, double* y) const {
  const double border = bordered ? x[n] : 0.0;
  for (long r = 0; r < n; ++r) {
    double s = diagonal[r] * x[r] + column[r] * border;
    if (r > 0) s += lower[r] * x[r - 1];
    if (r + 1 < n) s += upper[r] * x[r + 1];
    y[r] = s;
  }
  if (bordered) {
    double s = corner * border;
    for (long r = 0; r < n; ++r) s += row[r] * x[r];
    y[n] = s;
  }
}

bool BorderedTridiagonalLU::factor(const BorderedTridiagonal& a) {
  const long n = a.n;
  n_ = n;
  bordered_ = a.bordered;
  const auto size = static_cast<std::size_t>(std::max<long>(n, 0));
  l_.resize(size);
  inverse_d_.resize(size);
  scaled_u_.resize(size);
  scaled_u2_.resize(size);
  swapped_.resize(size);
  // From both ends where the rows are strictly diagonally dominant (checked on the way: no
  // interchanges needed), else by rows with interchanges.
  twisted_ = n >= 8 && factor_twisted(a);
  if (!twisted_ && n > 0 && !factor_tridiagonal(a)) return false;
  if (!bordered_) return true;
  z_ = a.column;
  solve_tridiagonal(z_.data());
  row_ = a.row;
  double cz = 0.0;
  for (long r = 0; r < n; ++r) cz += row_[r] * z_[r];
  schur_ = a.corner - cz;
  return schur_ != 0.0 && std::isfinite(schur_);
}

bool BorderedTridiagonalLU::factor_tridiagonal(const BorderedTridiagonal& a) {
  const long n = a.n;
  // One pass over the rows, the pivot row's diagonal d and upper entry u carried in registers
  // (not through memory, whose store-to-load latency would add to the chain of divisions).
  // Step i eliminates the entry below d; row i of U is (d, u, u2), stored divided by its pivot.
  double d = a.diagonal[0], u = n > 1 ? a.upper[0] : 0.0;
  for (long i = 0; i + 1 < n; ++i) {
    const double below = a.lower[i + 1], next_d = a.diagonal[i + 1];
    const double next_u = i + 2 < n ? a.upper[i + 1] : 0.0;
    if (std::abs(d) >= std::abs(below)) {
      if (d == 0.0) return false;
      const double inverse = 1.0 / d;
      l_[i] = below * inverse;
      inverse_d_[i] = inverse;
      scaled_u_[i] = u * inverse;
      scaled_u2_[i] = 0.0;
      swapped_[i] = 0;
      d = next_d - (below * u) / d;  // on the chain: one division and one subtraction
      u = next_u;
    } else {  // interchange rows i and i + 1 (as LAPACK's dgttrf)
      const double inverse = 1.0 / below, f = d * inverse;
      l_[i] = f;
      inverse_d_[i] = inverse;
      scaled_u_[i] = next_d * inverse;
      scaled_u2_[i] = next_u * inverse;
      swapped_[i] = 1;
      d = u - f * next_d;
      u = -f * next_u;
    }
  }
  if (d == 0.0) return false;
  inverse_d_[n - 1] = 1.0 / d;
  scaled_u_[n - 1] = scaled_u2_[n - 1] = 0.0;
  swapped_[n - 1] = 0;
  return true;
}

bool BorderedTridiagonalLU::factor_twisted(const BorderedTridiagonal& a) {
  // Eliminated from both ends towards the middle row m at once: the top rows downwards
  // (multipliers l_i = a_i+1 / d_i), the bottom rows upwards (l_i = c_i-1 / e_i), two independent
  // division chains in one loop. Strict diagonal dominance of every row, checked beside the
  // chains where it costs nothing, keeps every pivot away from zero without interchanges; false
  // where a row lacks it (or the middle pivot vanishes).
  const long n = a.n, m = n / 2;
  middle_ = m;
  long weak = 0;  // rows without strict dominance (the end rows have one neighbour)
  auto check = [&](long r) {
    const double off = (r > 0 ? std::abs(a.lower[r]) : 0.0) + (r + 1 < n ? std::abs(a.upper[r]) : 0.0);
    weak += !(std::abs(a.diagonal[r]) > off);
  };
  double d = a.diagonal[0], e = a.diagonal[n - 1];
  for (long k = 0; k + 1 < m || n - 1 - k > m + 1; ++k) {
    if (k + 1 < m) {  // top row k eliminates the lower entry of row k + 1
      const long i = k;
      check(i);
      const double inverse = 1.0 / d;
      l_[i] = a.lower[i + 1] * inverse;
      inverse_d_[i] = inverse;
      scaled_u_[i] = a.upper[i] * inverse;
      d = a.diagonal[i + 1] - (a.lower[i + 1] * a.upper[i]) / d;
    }
    if (n - 1 - k > m + 1) {  // bottom row i eliminates the upper entry of row i - 1
      const long i = n - 1 - k;
      check(i);
      const double inverse = 1.0 / e;
      l_[i] = a.upper[i - 1] * inverse;
      inverse_d_[i] = inverse;
      scaled_u_[i] = a.lower[i] * inverse;
      e = a.diagonal[i - 1] - (a.upper[i - 1] * a.lower[i]) / e;
    }
  }
  for (long r : {m - 1, m, m + 1}) check(r);
  if (weak > 0) return false;
  // The last pivots next to the middle: rows m - 1 and m + 1.
  inverse_d_[m - 1] = 1.0 / d;
  scaled_u_[m - 1] = a.upper[m - 1] * inverse_d_[m - 1];
  inverse_d_[m + 1] = 1.0 / e;
  scaled_u_[m + 1] = a.lower[m + 1] * inverse_d_[m + 1];
  middle_lower_ = a.lower[m] * inverse_d_[m - 1];
  middle_upper_ = a.upper[m] * inverse_d_[m + 1];
  const double pivot = a.diagonal[m] - middle_lower_ * a.upper[m - 1] - middle_upper_ * a.lower[m + 1];
  if (pivot == 0.0 || !std::isfinite(pivot)) return false;
  inverse_d_[m] = 1.0 / pivot;
  return true;
}

void BorderedTridiagonalLU::solve_twisted(double* b) const {
  const long n = n_, m = middle_;
  // Forward: both ends towards the middle, the running entries in registers; the top takes
  // m - 1 steps, the bottom n - m - 2 (one fewer when n is even).
  const long top_steps = m - 1, bottom_steps = n - m - 2;
  double top = b[0], bottom = b[n - 1];
  long k = 0;
  for (; k < bottom_steps; ++k) {
    b[k] = top;
    top = b[k + 1] - l_[k] * top;
    b[n - 1 - k] = bottom;
    bottom = b[n - 2 - k] - l_[n - 1 - k] * bottom;
  }
  for (; k < top_steps; ++k) {
    b[k] = top;
    top = b[k + 1] - l_[k] * top;
  }
  b[m - 1] = top;
  b[m + 1] = bottom;
  const double x_m = (b[m] - middle_lower_ * top - middle_upper_ * bottom) * inverse_d_[m];
  b[m] = x_m;
  // Backward: from the middle outwards, x_i = y_i / d_i - (c_i / d_i) x_i+1 above it and
  // x_i = z_i / e_i - (a_i / e_i) x_i-1 below.
  double up = x_m, down = x_m;
  long i = m - 1, j = m + 1;
  for (; i >= 0 && j < n; --i, ++j) {
    up = b[i] * inverse_d_[i] - scaled_u_[i] * up;
    b[i] = up;
    down = b[j] * inverse_d_[j] - scaled_u_[j] * down;
    b[j] = down;
  }
  for (; i >= 0; --i) {
    up = b[i] * inverse_d_[i] - scaled_u_[i] * up;
    b[i] = up;
  }
  for (; j < n; ++j) {
    down = b[j] * inverse_d_[j] - scaled_u_[j] * down;
    b[j] = down;
  }
}

void BorderedTridiagonalLU::solve_tridiagonal(double* b) const {
  if (twisted_) return solve_twisted(b);
  const long n = n_;
  if (n == 0) return;
  // Forward: L^-1 with the interchanges; the running entry x stays in a register.
  double x = b[0];
  for (long i = 0; i + 1 < n; ++i) {
    const double next = b[i + 1];
    const bool swap = swapped_[i] != 0;
    const double pivot_row = swap ? next : x, other = swap ? x : next;
    b[i] = pivot_row;
    x = other - l_[i] * pivot_row;
  }
  b[n - 1] = x;
  // Backward: U^-1 with U's rows divided by their pivots, x_i = b_i / d_i - (u_i / d_i) x_{i+1}
  // - (u2_i / d_i) x_{i+2}: one multiply-add on the chain per row.
  double x1 = b[n - 1] * inverse_d_[n - 1], x2 = 0.0;
  b[n - 1] = x1;
  for (long i = n - 2; i >= 0; --i) {
    const double x0 = (b[i] * inverse_d_[i] - scaled_u2_[i] * x2) - scaled_u_[i] * x1;
    b[i] = x0;
    x2 = x1;
    x1 = x0;
  }
}

void BorderedTridiagonalLU::solve(double* b) const {
  solve_tridiagonal(b);
  if (!bordered_) return;
  double cx = 0.0;
  for (long r = 0; r < n_; ++r) cx += row_[r] * b[r];
  const double y = (b[n_] - cx) / schur_;
  for (long r = 0; r < n_; ++r) b[r] -= z_[r] * y;
  b[n_] = y;
}

namespace {

// ---- the SUNMatrix ----

BorderedTridiagonal* matrix_content(SUNMatrix a) { return static_cast<BorderedTridiagonal*>(a->content); }

SUNMatrix_ID matrix_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }

int matrix_zero(SUNMatrix a) {
  matrix_content(a)->zero();
  return 0;
}

void matrix_destroy(SUNMatrix a) {
  if (!a) return;
  delete matrix_content(a);
  a->content = nullptr;
  SUNMatFreeEmpty(a);
}

int matrix_space(SUNMatrix a, long* real_words, long* integer_words) {
  *real_words = 5 * matrix_content(a)->n + 1;
  *integer_words = 2;
  return 0;
}

// ---- the SUNLinearSolver ----

struct SolverContent {
  BorderedTridiagonalLU lu;
  long last_flag = 0;
};

SolverContent* solver_content(SUNLinearSolver s) { return static_cast<SolverContent*>(s->content); }

SUNLinearSolver_Type solver_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID solver_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int solver_initialize(SUNLinearSolver s) {
  solver_content(s)->last_flag = 0;
  return 0;
}

int solver_setup(SUNLinearSolver s, SUNMatrix a) {
  SolverContent* c = solver_content(s);
  c->last_flag = c->lu.factor(*matrix_content(a)) ? 0 : SUNLS_LUFACT_FAIL;
  return static_cast<int>(c->last_flag);
}

int solver_solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, double) {
  SolverContent* c = solver_content(s);
  double* xd = NV_DATA_S(x);
  const double* bd = NV_DATA_S(b);
  if (xd != bd) std::copy(bd, bd + NV_LENGTH_S(b), xd);
  c->lu.solve(xd);
  c->last_flag = 0;
  return 0;
}

sunindextype solver_last_flag(SUNLinearSolver s) { return solver_content(s)->last_flag; }

int solver_free(SUNLinearSolver s) {
  if (!s) return 0;
  delete solver_content(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

}  // namespace

SUNMatrix new_bordered_tridiagonal_matrix(long n, bool bordered, SUNContext ctx) {
  SUNMatrix a = SUNMatNewEmpty(ctx);
  if (!a) return nullptr;
  a->ops->getid = matrix_id;
  a->ops->zero = matrix_zero;
  a->ops->destroy = matrix_destroy;
  a->ops->space = matrix_space;
  a->content = new BorderedTridiagonal(n, bordered);
  return a;
}

BorderedTridiagonal& bordered_tridiagonal(SUNMatrix a) { return *matrix_content(a); }

SUNLinearSolver new_bordered_tridiagonal_solver(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->ops->gettype = solver_type;
  s->ops->getid = solver_id;
  s->ops->initialize = solver_initialize;
  s->ops->setup = solver_setup;
  s->ops->solve = solver_solve;
  s->ops->lastflag = solver_last_flag;
  s->ops->free = solver_free;
  s->content = new SolverContent;
  return s;
}

}  // namespace gouge::continuum
