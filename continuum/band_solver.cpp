#include "continuum/band_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gouge::continuum {

long band_factor(double** cols, long n, long upper, long lower, long storage_upper, long* pivot) {
  // The rows above the band's own upper part hold the fill-in of the row interchanges.
  for (long c = 0; c < n; ++c) std::fill(cols[c], cols[c] + (storage_upper - upper), 0.0);
  for (long k = 0; k + 1 < n; ++k) {
    double* col_k = cols[k];
    double* diagonal = col_k + storage_upper;
    const long last_row = std::min(n - 1, k + lower);
    long l = k;
    double largest = std::abs(*diagonal);
    for (long i = k + 1; i <= last_row; ++i)
      if (std::abs(diagonal[i - k]) > largest) l = i, largest = std::abs(diagonal[i - k]);
    pivot[k] = l;
    if (diagonal[l - k] == 0.0) return k + 1;
    const bool swap = l != k;
    if (swap) std::swap(diagonal[l - k], *diagonal);
    // The multipliers -a(i,k)/a(k,k) below the diagonal.
    const double scale = -1.0 / *diagonal;
    for (long i = k + 1; i <= last_row; ++i) diagonal[i - k] *= scale;
    const long last_col = std::min(k + storage_upper, n - 1);
    for (long j = k + 1; j <= last_col; ++j) {
      double* col_j = cols[j] + storage_upper - j;  // col_j[i]: row i of column j
      const double a_kj = col_j[l];
      if (swap) {
        col_j[l] = col_j[k];
        col_j[k] = a_kj;
      }
      if (a_kj != 0.0)
        for (long i = k + 1; i <= last_row; ++i) col_j[i] += a_kj * diagonal[i - k];
    }
  }
  pivot[n - 1] = n - 1;
  return cols[n - 1][storage_upper] == 0.0 ? n : 0;
}

namespace {

/// band_solve for a band known at compile time (the transient's): the same operations, the
/// inner loops of fixed length away from the matrix's corners.
template <long Lower, long StorageUpper>
void band_solve_fixed(double* const* cols, long n, const long* pivot, double* b) {
  for (long k = 0; k + 1 < n; ++k) {  // L y = P b
    const long l = pivot[k];
    const double m = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = m;
    }
    const double* diagonal = cols[k] + StorageUpper;
    if (k + Lower <= n - 1) {
      for (long i = 1; i <= Lower; ++i) b[k + i] += m * diagonal[i];
    } else {
      for (long i = k + 1; i <= n - 1; ++i) b[i] += m * diagonal[i - k];
    }
  }
  for (long k = n - 1; k >= 0; --k) {  // U x = y
    const double* diagonal = cols[k] + StorageUpper;
    b[k] /= *diagonal;
    const double m = -b[k];
    if (k >= StorageUpper) {
      for (long i = -StorageUpper; i < 0; ++i) b[k + i] += m * diagonal[i];
    } else {
      for (long i = 0; i < k; ++i) b[i] += m * diagonal[i - k];
    }
  }
}

}  // namespace

void band_solve(double* const* cols, long n, long storage_upper, long lower, const long* pivot, double* b) {
  if (lower == 3 && storage_upper == 9) return band_solve_fixed<3, 9>(cols, n, pivot, b);
  for (long k = 0; k + 1 < n; ++k) {  // L y = P b
    const long l = pivot[k];
    const double m = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = m;
    }
    const double* diagonal = cols[k] + storage_upper;
    const long last_row = std::min(n - 1, k + lower);
    for (long i = k + 1; i <= last_row; ++i) b[i] += m * diagonal[i - k];
  }
  for (long k = n - 1; k >= 0; --k) {  // U x = y
    const double* diagonal = cols[k] + storage_upper;
    const long first_row = std::max(0L, k - storage_upper);
    b[k] /= *diagonal;
    const double m = -b[k];
    for (long i = first_row; i < k; ++i) b[i] += m * diagonal[i - k];
  }
}

namespace {

struct Content {
  std::vector<long> pivot;
  long last_flag = 0;
};

Content* content(SUNLinearSolver s) { return static_cast<Content*>(s->content); }

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int initialize(SUNLinearSolver s) {
  content(s)->last_flag = 0;
  return 0;
}

int setup(SUNLinearSolver s, SUNMatrix a) {
  Content* c = content(s);
  if (SUNMatGetID(a) != SUNMATRIX_BAND || SM_SUBAND_B(a) < std::min(SM_COLUMNS_B(a) - 1, SM_UBAND_B(a) + SM_LBAND_B(a)))
    return c->last_flag = SUNLS_ILL_INPUT;
  c->pivot.resize(static_cast<std::size_t>(SM_COLUMNS_B(a)));
  const long zero =
      band_factor(SM_COLS_B(a), SM_COLUMNS_B(a), SM_UBAND_B(a), SM_LBAND_B(a), SM_SUBAND_B(a), c->pivot.data());
  c->last_flag = zero;
  return zero > 0 ? SUNLS_LUFACT_FAIL : 0;
}

int solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, double) {
  const double* bd = NV_DATA_S(b);
  double* xd = NV_DATA_S(x);
  if (xd != bd) std::copy(bd, bd + NV_LENGTH_S(b), xd);
  band_solve(SM_COLS_B(a), SM_COLUMNS_B(a), SM_SUBAND_B(a), SM_LBAND_B(a), content(s)->pivot.data(), xd);
  content(s)->last_flag = 0;
  return 0;
}

sunindextype last_flag(SUNLinearSolver s) { return content(s)->last_flag; }

int free_solver(SUNLinearSolver s) {
  if (!s) return 0;
  delete content(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

}  // namespace

SUNLinearSolver new_band_solver(long size, SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->ops->gettype = type;
  s->ops->getid = id;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->lastflag = last_flag;
  s->ops->free = free_solver;
  auto* c = new Content;
  c->pivot.resize(static_cast<std::size_t>(size));
  s->content = c;
  return s;
}

}  // namespace gouge::continuum
