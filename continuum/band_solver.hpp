#pragma once
// A DIRECT SUNLinearSolver for SUNDIALS's band matrix, compiled here with the project's
// optimisation: LU with partial pivoting in the band storage (LINPACK's banded elimination,
// the same operations in the same order as SUNDIALS's SUNLinSol_Band, so the same factors),
// which Debian's unoptimised libsundials runs at a fraction of this CPU's speed (it was half of
// IDA's start-up time). The back substitution differs from SUNDIALS's: by rows of U divided by
// their pivots, once per factorisation, instead of by columns with a division per row, which put
// a division and a store-to-load round trip on the chain from one unknown to the next (2.4x
// faster solves on the transient's band; the solution agrees with SUNDIALS's to round-off, not to
// the last bit). IDA and KINSOL use it as they use SUNLinSol_Band; the matrix stays SUNDIALS's
// (its difference-quotient Jacobians still work).
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace gouge::continuum {

/// SUNDIALS's band matrix (SUNBandMatrix) with its zeroing replaced by one fill of its storage:
/// Debian's unoptimised libsundials zeroes it entry by entry, and IDA zeroes the matrix before
/// every Jacobian (4-7% of a start-up). nullptr when SUNDIALS cannot allocate it.
SUNMatrix new_band_matrix(long size, long upper, long lower, SUNContext ctx);
/// The solver for band matrices of `size` rows (nullptr when SUNDIALS cannot allocate it).
SUNLinearSolver new_band_solver(long size, SUNContext ctx);

/// LU of the band matrix stored as SUNDIALS does (column j at cols[j], row i of it at
/// cols[j][i - j + storage_upper], storage_upper = upper + lower), in place, pivots in `pivot`.
/// 0 on success, else k + 1 for the first zero pivot k.
long band_factor(double** cols, long n, long upper, long lower, long storage_upper, long* pivot);
/// The rows of U from band_factor's factors, divided by their pivots: row k at rows + k (s + 1),
/// s = storage_upper, holds 1 / u_kk, then u_k,k+i / u_kk for i = 1 .. s (0 past the matrix).
void band_scaled_rows(double* const* cols, long n, long storage_upper, double* rows);
/// Solves with the factors of band_factor and their band_scaled_rows, b in place.
void band_solve(double* const* cols, long n, long storage_upper, long lower, const long* pivot, const double* rows,
                double* b);

}  // namespace gouge::continuum
