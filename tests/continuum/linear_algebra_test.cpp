// gouge's own SUNDIALS pieces against references: the serial vector operations against
// SUNDIALS's nvector_serial on the same data, and the bordered tridiagonal factorisation
// against the matrix it factors (residual of the solve).
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <cmath>
#include <random>
#include <vector>

#include "continuum/band_solver.hpp"
#include "continuum/bordered_tridiagonal.hpp"
#include "continuum/serial_vector.hpp"
#include "continuum/sundials_support.hpp"

namespace gouge::continuum {
namespace {

struct Pair {
  N_Vector ours, library;
};

class SerialVectorTest : public ::testing::Test {
 protected:
  Context ctx;
  std::mt19937 rng{7};
  std::vector<N_Vector> owned;
  ~SerialVectorTest() override {
    for (N_Vector v : owned) N_VDestroy(v);
  }
  /// The same random values (some zero, some negative) in one vector of each kind.
  Pair random_pair(long n) {
    Pair p{new_serial_vector(n, ctx), N_VNew_Serial(n, ctx)};
    owned.push_back(p.ours);
    owned.push_back(p.library);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (long i = 0; i < n; ++i) {
      const double x = i % 7 == 3 ? 0.0 : u(rng);
      NV_Ith_S(p.ours, i) = NV_Ith_S(p.library, i) = x;
    }
    return p;
  }
  static void expect_same(N_Vector a, N_Vector b) {
    for (long i = 0; i < NV_LENGTH_S(a); ++i) EXPECT_EQ(NV_Ith_S(a, i), NV_Ith_S(b, i)) << i;
  }
};

TEST_F(SerialVectorTest, EveryOperationAgreesWithNvectorSerial) {
  // Element-wise operations are the same arithmetic: equal bit for bit. Reductions sum in four
  // interleaved parts instead of one: equal to 1e-14 relative (a few roundings of a 37-term sum).
  for (long n : {1L, 5L, 37L}) {
    const Pair x = random_pair(n), y = random_pair(n), z = random_pair(n), w = random_pair(n);
    for (double a : {1.0, -1.0, 0.7})
      for (double b : {1.0, -1.0, -2.5}) {
        N_VLinearSum(a, x.ours, b, y.ours, z.ours);
        N_VLinearSum(a, x.library, b, y.library, z.library);
        expect_same(z.ours, z.library);
      }
    N_VProd(x.ours, y.ours, z.ours), N_VProd(x.library, y.library, z.library), expect_same(z.ours, z.library);
    N_VScale(3.0, x.ours, z.ours), N_VScale(3.0, x.library, z.library), expect_same(z.ours, z.library);
    N_VAbs(x.ours, z.ours), N_VAbs(x.library, z.library), expect_same(z.ours, z.library);
    N_VCompare(0.5, x.ours, z.ours), N_VCompare(0.5, x.library, z.library), expect_same(z.ours, z.library);
    N_VAddConst(x.ours, 0.25, z.ours), N_VAddConst(x.library, 0.25, z.library), expect_same(z.ours, z.library);
    EXPECT_EQ(N_VInvTest(x.ours, z.ours), N_VInvTest(x.library, z.library));
    // Constraints: 0, +-1, +-2 against values of either sign and zeros.
    for (long i = 0; i < n; ++i) NV_Ith_S(w.ours, i) = NV_Ith_S(w.library, i) = static_cast<double>(i % 5) - 2.0;
    EXPECT_EQ(N_VConstrMask(w.ours, x.ours, z.ours), N_VConstrMask(w.library, x.library, z.library));
    expect_same(z.ours, z.library);
    EXPECT_EQ(N_VMin(x.ours), N_VMin(x.library));
    EXPECT_EQ(N_VMaxNorm(x.ours), N_VMaxNorm(x.library));
    EXPECT_EQ(N_VMinQuotient(x.ours, y.ours), N_VMinQuotient(x.library, y.library));
    const double tol = 1e-14;
    EXPECT_NEAR(N_VDotProd(x.ours, y.ours), N_VDotProd(x.library, y.library),
                tol * N_VDotProd(x.library, x.library) + 1e-300);
    EXPECT_NEAR(N_VWrmsNorm(x.ours, y.ours), N_VWrmsNorm(x.library, y.library),
                tol * N_VWrmsNorm(x.library, y.library));
    EXPECT_NEAR(N_VWrmsNormMask(x.ours, y.ours, w.ours), N_VWrmsNormMask(x.library, y.library, w.library),
                tol * N_VWrmsNorm(x.library, y.library));
    EXPECT_NEAR(N_VWL2Norm(x.ours, y.ours), N_VWL2Norm(x.library, y.library), tol * N_VWL2Norm(x.library, y.library));
    EXPECT_NEAR(N_VL1Norm(x.ours), N_VL1Norm(x.library), tol * N_VL1Norm(x.library));
    // Clones keep gouge's operations.
    N_Vector c = N_VClone(x.ours);
    EXPECT_EQ(c->ops->nvlinearsum, x.ours->ops->nvlinearsum);
    EXPECT_NE(c->ops->nvlinearsum, x.library->ops->nvlinearsum);
    N_VDestroy(c);
  }
}

/// A random bordered tridiagonal matrix; `weak_diagonal` makes most pivots need interchanges,
/// else the diagonal dominates its row strictly (the factorisation from both ends from n = 8).
BorderedTridiagonal random_matrix(long n, bool bordered, bool weak_diagonal, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BorderedTridiagonal a(n, bordered);
  for (long r = 0; r < n; ++r) {
    a.lower[r] = r > 0 ? u(rng) : 0.0;
    a.upper[r] = r + 1 < n ? u(rng) : 0.0;
    a.diagonal[r] = weak_diagonal ? (r % 3 == 0 ? 0.0 : 0.01 * u(rng)) : 3.0 + u(rng);
    a.column[r] = bordered ? u(rng) : 0.0;
    a.row[r] = bordered ? u(rng) : 0.0;
  }
  a.corner = bordered ? 2.0 + u(rng) : 0.0;
  return a;
}

TEST(BorderedTridiagonal, SolvesWithAndWithoutInterchangesAndBorder) {
  // The residual of the solve, |A x - b| / (|A| |x|), at the level of a backward-stable
  // elimination (1e-13 for n = 200; partial pivoting bounds the growth by 2^... only in theory,
  // tridiagonal growth is at most 2x per step in practice).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool bordered : {false, true})
    for (bool weak : {false, true})
      for (long n : {1L, 2L, 3L, 8L, 9L, 200L, 201L}) {  // strong diagonals from n = 8: eliminated from both ends
        const BorderedTridiagonal a = random_matrix(n, bordered, weak, rng);
        BorderedTridiagonalLU lu;
        if (!lu.factor(a)) {
          // Only a matrix with a singular block may refuse: n = 1 with a zero diagonal.
          EXPECT_TRUE(weak && n == 1) << n;
          continue;
        }
        std::vector<double> b(a.size()), x(a.size()), back(a.size());
        for (double& v : b) v = u(rng);
        x = b;
        lu.solve(x.data());
        a.multiply(x.data(), back.data());
        double worst = 0.0, size = 0.0;
        for (long i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(back[i] - b[i])), size += std::abs(x[i]);
        EXPECT_LT(worst, 1e-12 * std::max(1.0, size)) << "n " << n << " bordered " << bordered << " weak " << weak;
      }
}

TEST(BorderedTridiagonal, RefusesASingularBlock) {
  // T = [[0, 0], [0, 1]] is singular: the factorisation says so (the steady RBC solve then
  // falls back to SUNDIALS's band solver on the interleaved form).
  BorderedTridiagonal a(2, true);
  a.diagonal = {0.0, 1.0};
  a.row = {1.0, 1.0};
  a.column = {1.0, 0.0};
  a.corner = 1.0;
  BorderedTridiagonalLU lu;
  EXPECT_FALSE(lu.factor(a));
}

TEST(BandSolver, AgreesWithSunLinSolBandToRoundOff) {
  // The same elimination in the same order (the same factors); the back substitution by scaled
  // rows rounds differently, so the solutions agree to round-off, not bit for bit: both
  // residuals |A x - b| at a backward-stable level (1e-13 |A| |x|, as the tridiagonal test), and
  // the two solutions within 1e-11 of |x| (cond(A) eps for these random 40-row bands, whose
  // condition numbers stay below 1e4). For the transient's band (6 above, 3 below: the
  // register path of the forward sweep and the fixed-length back substitution) and another (2,
  // 1), with weak diagonals so that rows are interchanged.
  Context ctx;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto [upper, lower] : {std::pair<long, long>{6, 3}, {2, 1}})
    for (long n : {1L, 2L, 4L, 5L, 40L}) {
      SUNMatrix a = SUNBandMatrix(n, upper, lower, ctx), b = SUNBandMatrix(n, upper, lower, ctx);
      std::vector<double> dense(n * n, 0.0);
      for (long j = 0; j < n; ++j)
        for (long i = std::max(0L, j - upper); i <= std::min(n - 1, j + lower); ++i)
          dense[i * n + j] = SM_ELEMENT_B(a, i, j) = SM_ELEMENT_B(b, i, j) = i == j ? 0.1 * u(rng) : u(rng);
      N_Vector rhs = N_VNew_Serial(n, ctx), x_ours = N_VNew_Serial(n, ctx), x_theirs = N_VNew_Serial(n, ctx);
      for (long i = 0; i < n; ++i) NV_Ith_S(rhs, i) = u(rng);
      SUNLinearSolver ours = new_band_solver(n, ctx), theirs = SUNLinSol_Band(rhs, b, ctx);
      ASSERT_EQ(SUNLinSolSetup(ours, a), 0);
      ASSERT_EQ(SUNLinSolSetup(theirs, b), 0);
      SUNLinSolSolve(ours, a, x_ours, rhs, 0.0);
      SUNLinSolSolve(theirs, b, x_theirs, rhs, 0.0);
      double size = 0.0, norm = 0.0;
      for (long i = 0; i < n; ++i) size += std::abs(NV_Ith_S(x_theirs, i));
      for (long i = 0; i < n * n; ++i) norm = std::max(norm, std::abs(dense[i]));
      for (N_Vector x : {x_ours, x_theirs})
        for (long i = 0; i < n; ++i) {
          double r = -NV_Ith_S(rhs, i);
          for (long j = 0; j < n; ++j) r += dense[i * n + j] * NV_Ith_S(x, j);
          EXPECT_LT(std::abs(r), 1e-13 * norm * size) << n << " " << i;
        }
      for (long i = 0; i < n; ++i)
        EXPECT_NEAR(NV_Ith_S(x_ours, i), NV_Ith_S(x_theirs, i), 1e-11 * size) << n << " " << i;
      SUNLinSolFree(ours);
      SUNLinSolFree(theirs);
      N_VDestroy(rhs), N_VDestroy(x_ours), N_VDestroy(x_theirs);
      SUNMatDestroy(a), SUNMatDestroy(b);
    }
}

}  // namespace
}  // namespace gouge::continuum
