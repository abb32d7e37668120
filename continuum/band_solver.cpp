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

void band_scaled_rows(double* const* cols, long n, long storage_upper, double* rows) {
  const long width = storage_upper + 1;
  for (long k = 0; k < n; ++k) {
    double* row = rows + k * width;
    const double inverse = 1.0 / cols[k][storage_upper];
    row[0] = inverse;
    for (long i = 1; i <= storage_upper; ++i)  // U(k, k + i) sits in column k + i, at storage row storage_upper - i
      row[i] = k + i < n ? cols[k + i][storage_upper - i] * inverse : 0.0;
  }
}

namespace {

/// L y = P b: the multipliers of column k (stored negated below its diagonal) added into the
/// rows below, after the interchange of step k. For the transient's band (3 below) the four
/// entries b_k .. b_k+3 the step touches are carried in registers from step to step, not
/// through memory (the same operations in the same order).
void forward_lower3(double* const* cols, long n, long storage_upper, const long* pivot, double* b) {
  long k = 0;
  if (n >= 4) {
    double w0 = b[0], w1 = b[1], w2 = b[2], w3 = b[3];
    for (; k + 3 <= n - 1; ++k) {
      switch (pivot[k] - k) {  // the interchange of rows k and l
        case 1:
          std::swap(w0, w1);
          break;
        case 2:
          std::swap(w0, w2);
          break;
        case 3:
          std::swap(w0, w3);
          break;
        default:
          break;
      }
      const double m = w0;
      const double* diagonal = cols[k] + storage_upper;
      w1 += m * diagonal[1];
      w2 += m * diagonal[2];
      w3 += m * diagonal[3];
      b[k] = w0;
      w0 = w1;
      w1 = w2;
      w2 = w3;
      w3 = k + 4 < n ? b[k + 4] : 0.0;
    }
    b[k] = w0;
    b[k + 1] = w1;
    b[k + 2] = w2;
  }
  for (; k + 1 < n; ++k) {  // the last rows, where the band is cut by the matrix's corner
    const long l = pivot[k];
    const double m = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = m;
    }
    const double* diagonal = cols[k] + storage_upper;
    for (long i = k + 1; i <= std::min(n - 1, k + 3); ++i) b[i] += m * diagonal[i - k];
  }
}

void forward(double* const* cols, long n, long storage_upper, long lower, const long* pivot, double* b) {
  if (lower == 3) return forward_lower3(cols, n, storage_upper, pivot, b);
  for (long k = 0; k + 1 < n; ++k) {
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
}

/// U x = y by rows, U's rows divided by their pivots (band_scaled_rows): x_k = y_k / u_kk -
/// sum_i (u_k,k+i / u_kk) x_k+i, the terms of the farther unknowns first, so that the chain
/// from x_k+1 to x_k is one multiply and one subtraction, x_k+1 held in a register.
template <long StorageUpper>
void backward_fixed(long n, const double* rows, double* b) {
  constexpr long width = StorageUpper + 1;
  double next = 0.0;  // x_{k+1}
  for (long k = n - 1; k >= 0; --k) {
    const double* row = rows + k * width;
    double x = b[k] * row[0];
    if (k + StorageUpper < n) {
      for (long i = StorageUpper; i >= 2; --i) x -= row[i] * b[k + i];
    } else {
      for (long i = n - 1 - k; i >= 2; --i) x -= row[i] * b[k + i];
    }
    if (k + 1 < n) x -= row[1] * next;
    b[k] = x;
    next = x;
  }
}

void backward(long n, long storage_upper, const double* rows, double* b) {
  if (storage_upper == 9) return backward_fixed<9>(n, rows, b);
  const long width = storage_upper + 1;
  for (long k = n - 1; k >= 0; --k) {
    const double* row = rows + k * width;
    double x = b[k] * row[0];
    for (long i = std::min(storage_upper, n - 1 - k); i >= 1; --i) x -= row[i] * b[k + i];
    b[k] = x;
  }
}

}  // namespace

void band_solve(double* const* cols, long n, long storage_upper, long lower, const long* pivot, const double* rows,
                double* b) {
  forward(cols, n, storage_upper, lower, pivot, b);
  backward(n, storage_upper, rows, b);
}

namespace {

struct Content {
  std::vector<long> pivot;
  std::vector<double> rows;  // U's rows divided by their pivots (band_scaled_rows)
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
  if (zero > 0) return SUNLS_LUFACT_FAIL;
  c->rows.resize(static_cast<std::size_t>(SM_COLUMNS_B(a) * (SM_SUBAND_B(a) + 1)));
  band_scaled_rows(SM_COLS_B(a), SM_COLUMNS_B(a), SM_SUBAND_B(a), c->rows.data());
  return 0;
}

int solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, double) {
  const double* bd = NV_DATA_S(b);
  double* xd = NV_DATA_S(x);
  if (xd != bd) std::copy(bd, bd + NV_LENGTH_S(b), xd);
  band_solve(SM_COLS_B(a), SM_COLUMNS_B(a), SM_SUBAND_B(a), SM_LBAND_B(a), content(s)->pivot.data(),
             content(s)->rows.data(), xd);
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

namespace {

int zero_band(SUNMatrix a) {
  std::fill(SM_DATA_B(a), SM_DATA_B(a) + SM_LDATA_B(a), 0.0);
  return 0;
}

}  // namespace

SUNMatrix new_band_matrix(long size, long upper, long lower, SUNContext ctx) {
  SUNMatrix a = SUNBandMatrix(size, upper, lower, ctx);
  if (a) a->ops->zero = zero_band;
  return a;
}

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
