#pragma once
// A DIRECT SUNLinearSolver for SUNDIALS's band matrix, compiled here with the project's
// optimisation: LU with partial pivoting in the band storage (LINPACK's banded elimination,
// the same operations in the same order as SUNDIALS's SUNLinSol_Band, so the same numbers),
// which Debian's unoptimised libsundials runs at a fraction of this CPU's speed (it was half of
// IDA's start-up time). Multiplying by reciprocal pivots instead of dividing gave 6% more and
// other last bits: not taken. IDA and KINSOL use it as they use SUNLinSol_Band; the matrix stays
// SUNDIALS's (its difference-quotient Jacobians still work).
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace gouge::continuum {

/// The solver for band matrices of `size` rows (nullptr when SUNDIALS cannot allocate it).
SUNLinearSolver new_band_solver(long size, SUNContext ctx);

/// LU of the band matrix stored as SUNDIALS does (column j at cols[j], row i of it at
/// cols[j][i - j + storage_upper], storage_upper = upper + lower), in place, pivots in `pivot`.
/// 0 on success, else k + 1 for the first zero pivot k.
long band_factor(double** cols, long n, long upper, long lower, long storage_upper, long* pivot);
/// Solves with the factors of band_factor, b in place.
void band_solve(double* const* cols, long n, long storage_upper, long lower, const long* pivot, double* b);

}  // namespace gouge::continuum
