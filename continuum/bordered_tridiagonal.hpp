#pragma once
// The linear systems of gouge's steady Newton solves, as a SUNDIALS matrix and linear solver
// of gouge's own (SUNDIALS's extension points: a SUNMATRIX_CUSTOM and a DIRECT SUNLinearSolver
// that KINSOL drives like its band solver):
//   SBC   tridiagonal T (the fluidity rows at fixed mu);
//   RBC   T bordered by the friction: unknowns (g_0 .. g_{n-1}, mu), a last column dF_j/dmu
//         and a last row (the wall velocity constraint), solved by block elimination
//         (T z = b once per factorisation, the Schur complement e - c.z a scalar).
// T is factorised in O(n) time and memory: where every row is strictly diagonally dominant
// (the Kamrin-Koval rows always are) from both ends towards the middle row at once (two
// independent chains of divisions, no interchanges needed), else with partial pivoting (row
// interchanges, as LAPACK's dgttrf). Against SUNDIALS's band LU on the interleaved 3n form this
// is 3x fewer unknowns and no bandwidth. A zero pivot or a vanishing Schur complement is reported as a recoverable
// failure (SUNLS_LUFACT_FAIL), so that the caller can fall back to the band solver.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <vector>

namespace gouge::continuum {

/// Rows r = 0 .. n-1 of T: lower[r] x_{r-1} + diagonal[r] x_r + upper[r] x_{r+1} (+ column[r] y);
/// when bordered, row n: sum_r row[r] x_r + corner y.
struct BorderedTridiagonal {
  long n = 0;
  bool bordered = false;
  std::vector<double> lower, diagonal, upper, column, row;
  double corner = 0.0;

  BorderedTridiagonal(long size, bool with_border);
  void zero();
  /// The matrix's size: n, or n + 1 with the border.
  long size() const { return bordered ? n + 1 : n; }
  /// y = A x, for tests.
  void multiply(const double* x, double* y) const;
};

/// The factorisation of a BorderedTridiagonal and its solves.
class BorderedTridiagonalLU {
 public:
  /// False (and the factors unusable) at a zero pivot or a zero Schur complement.
  bool factor(const BorderedTridiagonal& a);
  /// Solves A x = b in place.
  void solve(double* b) const;

 private:
  bool factor_tridiagonal(const BorderedTridiagonal& a);
  bool factor_twisted(const BorderedTridiagonal& a);
  void solve_tridiagonal(double* b) const;
  void solve_twisted(double* b) const;
  long n_ = 0;
  bool bordered_ = false;
  std::vector<double> l_, inverse_d_, scaled_u_, scaled_u2_, row_, z_;
  std::vector<unsigned char> swapped_;
  double schur_ = 0.0;
  bool twisted_ = false;  // factored from both ends (factor_twisted) rather than by rows with interchanges
  long middle_ = 0;
  double middle_lower_ = 0.0, middle_upper_ = 0.0;
};

/// A SUNMatrix holding a BorderedTridiagonal (SUNMatZero and SUNMatDestroy work on it).
SUNMatrix new_bordered_tridiagonal_matrix(long n, bool bordered, SUNContext ctx);
BorderedTridiagonal& bordered_tridiagonal(SUNMatrix a);
/// The DIRECT linear solver for it.
SUNLinearSolver new_bordered_tridiagonal_solver(SUNContext ctx);

}  // namespace gouge::continuum
