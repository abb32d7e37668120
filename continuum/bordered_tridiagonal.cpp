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
  std::fill(column.begin(), column.end(), 0.0);
  std::fill(row.begin(), row.end(), 0.0);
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
  // l_[i]: the multiplier of step i (row i+1 below row i); d_, u_, u2_ the rows of U.
  l_.assign(a.lower.begin() + std::min<long>(1, n), a.lower.end());
  d_ = a.diagonal;
  u_.assign(a.upper.begin(), a.upper.end());
  u2_.assign(static_cast<std::size_t>(std::max<long>(n, 0)), 0.0);
  swapped_.assign(static_cast<std::size_t>(std::max<long>(n, 0)), 0);
  inverse_d_.resize(d_.size());
  for (long i = 0; i + 1 < n; ++i) {
    if (std::abs(d_[i]) >= std::abs(l_[i])) {
      if (d_[i] == 0.0) return false;
      inverse_d_[i] = 1.0 / d_[i];
      const double f = l_[i] * inverse_d_[i];
      l_[i] = f;
      d_[i + 1] -= f * u_[i];
    } else {  // interchange rows i and i + 1
      inverse_d_[i] = 1.0 / l_[i];
      const double f = d_[i] * inverse_d_[i];
      d_[i] = l_[i];
      l_[i] = f;
      const double t = u_[i];
      u_[i] = d_[i + 1];
      d_[i + 1] = t - f * d_[i + 1];
      if (i + 2 < n) {
        u2_[i] = u_[i + 1];
        u_[i + 1] = -f * u_[i + 1];
      }
      swapped_[i] = 1;
    }
  }
  if (n > 0 && d_[n - 1] == 0.0) return false;
  if (n > 0) inverse_d_[n - 1] = 1.0 / d_[n - 1];
  if (!bordered_) return true;
  z_ = a.column;
  solve_tridiagonal(z_.data());
  row_ = a.row;
  double cz = 0.0;
  for (long r = 0; r < n; ++r) cz += row_[r] * z_[r];
  schur_ = a.corner - cz;
  return schur_ != 0.0 && std::isfinite(schur_);
}

void BorderedTridiagonalLU::solve_tridiagonal(double* b) const {
  const long n = n_;
  for (long i = 0; i + 1 < n; ++i) {
    if (!swapped_[i]) {
      b[i + 1] -= l_[i] * b[i];
    } else {
      const double t = b[i];
      b[i] = b[i + 1];
      b[i + 1] = t - l_[i] * b[i];
    }
  }
  if (n == 0) return;
  b[n - 1] *= inverse_d_[n - 1];
  if (n > 1) b[n - 2] = (b[n - 2] - u_[n - 2] * b[n - 1]) * inverse_d_[n - 2];
  for (long i = n - 3; i >= 0; --i) b[i] = (b[i] - u_[i] * b[i + 1] - u2_[i] * b[i + 2]) * inverse_d_[i];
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
