// Steady KINSOL solutions against closed forms, convergence order, tails, failures.
#include "continuum/steady_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_columns.hpp"

namespace gouge::continuum {
namespace {

Column ngf_column(int cells, double H = 40.0) { return testing::ngf_column(cells, H); }

double max_profile_error(const Column& c, double mu) {
  const SteadyProfile p = solve_steady_stress(c, mu, ModelSpec{});
  EXPECT_EQ(p.status, SolveStatus::converged) << p.message;
  double err = 0;
  for (int j = 0; j < c.cells; ++j) err = std::max(err, std::abs(p.fluidity[j] - analytic_fluidity(c, mu, p.y[j])));
  return err;
}

TEST(SteadySolver, UniformMuNgfMatchesCoshProfileWithSecondOrderConvergence) {
  const double mu = 0.29;
  const double e64 = max_profile_error(ngf_column(64), mu), e128 = max_profile_error(ngf_column(128), mu),
               e256 = max_profile_error(ngf_column(256), mu);
  const double g_w = 2e-4;
  std::printf("max |g - g_exact| / g_w: 64 cells %.3e, 128 %.3e, 256 %.3e\n", e64 / g_w, e128 / g_w, e256 / g_w);
  // Second-order scheme: error ~ (h/xi)^2 / 12 = 1.3e-4 g_w at 256 cells (h = 0.16, xi = 3.9).
  EXPECT_LT(e256, 5e-4 * g_w);
  // Second order: halving h divides the error by 4 (ghost-cell Dirichlet and centred Laplacian).
  EXPECT_NEAR(std::log2(e64 / e128), 2.0, 0.15);
  EXPECT_NEAR(std::log2(e128 / e256), 2.0, 0.15);
}

TEST(SteadySolver, LocalModelIsTheLocalLimitOfNgf) {
  // The local model (g = g_loc everywhere) against KINSOL's NGF solve with a vanishing
  // cooperativity (A = 1e-3: xi = A / sqrt(mu - mu_s) ~ 0.01 d, far below a cell of 0.625 d),
  // where the nonlocal term only touches the wall cells: the same friction to 1e-4 relative
  // and the same velocity profile to 1e-3 V. And its friction is Eq. 5 at the mean rate
  // (I = V / (H sqrt(N / rho)) = 2e-3 / (40 x 0.00886) = 5.64e-3: mu = 0.258 + 0.85 I^0.81).
  Column local = ngf_column(64);
  local.kind = ModelKind::local;
  Column ngf = ngf_column(64);
  ngf.amplitude = 1e-3;
  const double V = 2e-3;
  const SteadyProfile a = solve_steady_rate(local, V, ModelSpec{}), b = solve_steady_rate(ngf, V, ModelSpec{});
  ASSERT_EQ(a.status, SolveStatus::converged);
  ASSERT_EQ(b.status, SolveStatus::converged) << b.message;
  EXPECT_NEAR(a.friction, 0.258 + 0.85 * std::pow(2e-3 / (40.0 * std::sqrt(1e-4 / (4.0 / M_PI))), 0.81), 1e-14);
  EXPECT_NEAR(a.friction, b.friction, 1e-4 * a.friction);
  ASSERT_EQ(a.velocity.size(), b.velocity.size());
  for (std::size_t j = 0; j < a.velocity.size(); ++j) EXPECT_NEAR(a.velocity[j], b.velocity[j], 1e-3 * V) << j;
  EXPECT_NEAR(a.wall_velocity, V, 1e-15);
}

TEST(SteadySolver, Eq6LocalLawGivesTheSbcInertialNumberOfThePaper) {
  // With Neumann walls the NGF solution is uniform at g_loc, so the layer's I is the local
  // law's: Eq. 6 at N = 1e-3 when the law inverts Eq. 6, Eq. 5's inverse otherwise.
  for (double mu : {0.275, 0.31, 0.38}) {
    Column c = ngf_column(64);
    c.normal_stress = 1e-3;
    c.bottom.kind = c.top.kind = WallKind::neumann;
    Laws laws;
    ModelSpec spec;
    spec.local_law = LocalRheology::eq6;
    c.law = local_law(laws, spec);
    const SteadyProfile p6 = solve_steady_stress(c, mu, spec);
    ASSERT_EQ(p6.status, SolveStatus::converged) << p6.message;
    EXPECT_NEAR(p6.inertial_number, sbc_inertial_number(laws, mu, 1e-3), 1e-8 * p6.inertial_number);
    c.law = local_law(laws, ModelSpec{});
    const SteadyProfile p5 = solve_steady_stress(c, mu, ModelSpec{});
    EXPECT_NEAR(p5.inertial_number, inertial_number_for(laws.friction, mu), 1e-8 * p5.inertial_number);
    EXPECT_GT(p6.inertial_number, 1.1 * p5.inertial_number);  // the shift is 19-97% here
  }
}

TEST(SteadySolver, NeumannWallsGiveUniformShearForAnyAmplitude) {
  for (double A : {0.3, 0.7, 2.0}) {
    Column c = ngf_column(64);
    c.amplitude = A;
    c.bottom.kind = c.top.kind = WallKind::neumann;
    const double V = 2e-3;
    const SteadyProfile p = solve_steady_rate(c, V, ModelSpec{});
    ASSERT_EQ(p.status, SolveStatus::converged) << p.message;
    const double I = V / (c.thickness * std::sqrt(c.normal_stress / units::grain_density));
    EXPECT_NEAR(p.friction, friction(c.law.friction, I), 1e-9);  // Newton tolerance
    for (double r : p.shear_rate) EXPECT_NEAR(r, V / c.thickness, 1e-9 * V / c.thickness);
  }
}

TEST(SteadySolver, BelowYieldFlowIsWallLocalizedWithClosedFormVelocity) {
  // g_loc = 0 below mu_s: g = g_w cosh((y - H/2)/xi) / cosh(H/(2 xi)), V = 2 mu xi g_w tanh(H/(2 xi)).
  Column c = ngf_column(256);
  const double mu = 0.24, g_w = 2e-4;
  const SteadyProfile p = solve_steady_stress(c, mu, ModelSpec{});
  ASSERT_EQ(p.status, SolveStatus::converged) << p.message;
  const double xi = c.amplitude / std::sqrt(c.law.friction.mu_qs - mu);
  const double expected = 2 * mu * xi * g_w * std::tanh(c.thickness / (2 * xi));
  // Second-order error ~ (h/xi)^2 / 12 = 8e-5 at 256 cells (h = 0.16, xi = 5.2): allow 3e-4.
  EXPECT_NEAR(p.wall_velocity / expected, 1.0, 3e-4);
  // Localized at the walls: the middle shears cosh((y_mid - H/2)/xi) / cosh((y_0 - H/2)/xi) ~ 0.045
  // times as fast as the first cell.
  const int mid = c.cells / 2;
  const double expected_ratio =
      std::cosh((p.y[mid] - c.thickness / 2) / xi) / std::cosh((p.y[0] - c.thickness / 2) / xi);
  EXPECT_NEAR(p.shear_rate[mid] / p.shear_rate[0] / expected_ratio, 1.0, 1e-3);
}

TEST(SteadySolver, TailDecayLengthFollowsInverseSquareRootOfMuMinusMuS) {
  // Fit log(excess shear rate) near the bottom wall of the solver's own profiles.
  for (double alpha : {0.5, 0.4}) {
    std::vector<double> log_excess, log_lengths;
    for (double mu : {0.27, 0.29, 0.32, 0.36}) {
      Column c = ngf_column(400, 80.0);
      c.alpha = alpha;
      c.bottom.fluidity = c.top.fluidity = 2e-2;  // above g_loc for every mu here: an excess tail
      const SteadyProfile p = solve_steady_stress(c, mu, ModelSpec{});
      ASSERT_EQ(p.status, SolveStatus::converged) << p.message;
      const double bulk = p.shear_rate[c.cells / 2];
      // Least-squares slope of log(gammadot - bulk) over y in [1, 8] d.
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int m = 0;
      for (int j = 0; j < c.cells; ++j) {
        if (p.y[j] < 1.0 || p.y[j] > 8.0) continue;
        const double x = p.y[j], yv = std::log(p.shear_rate[j] - bulk);
        sx += x, sy += yv, sxx += x * x, sxy += x * yv, ++m;
      }
      const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
      log_excess.push_back(std::log(mu - c.law.friction.mu_qs));
      log_lengths.push_back(std::log(-1.0 / slope));
    }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const int m = static_cast<int>(log_excess.size());
    for (int k = 0; k < m; ++k)
      sx += log_excess[k], sy += log_lengths[k], sxx += log_excess[k] * log_excess[k],
          sxy += log_excess[k] * log_lengths[k];
    const double exponent = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    // Exact for the continuum (xi = A/|mu-mu_s|^alpha); the fit window and grid cost < 0.02.
    EXPECT_NEAR(exponent, -alpha, 0.02) << "alpha " << alpha;
  }
}

TEST(SteadySolver, RateControlFindsThePhysicalBranchAndCountsRoots) {
  Column c = ngf_column(128);
  const double V = 1e-2;  // above V(mu_s+) = mu_s g_w H = 2.06e-3: one root
  const SteadyProfile p = solve_steady_rate(c, V, ModelSpec{});
  ASSERT_EQ(p.status, SolveStatus::converged) << p.message;
  EXPECT_NEAR(p.wall_velocity, V, 1e-9 * V);
  EXPECT_NEAR(analytic_wall_velocity(c, p.friction) / V, 1.0, 1e-3);  // grid error of the cosh integral
  EXPECT_EQ(p.roots, 1);
  ASSERT_EQ(p.branches.size(), 1u);
  EXPECT_NEAR(p.branches[0], p.friction, 1e-3 * p.friction);  // the grid error above
  // Below mu_s, V(mu) = 2 mu xi g_w tanh(H / 2 xi) rises from 0 to V(mu_s) = mu_s g_w H (the
  // creeping branch); just above mu_s it first falls (the wall term) then rises (g_loc). A V
  // between that minimum and V(mu_s) has three roots: one creeping, two flowing; the solver
  // returns the upper, rate-strengthening one.
  const double mu_s = c.law.friction.mu_qs;
  double v_min = 1e300, mu_at_min = mu_s;
  for (int k = 1; k <= 2000; ++k) {
    const double mu = mu_s + 0.05 * k / 2000.0;
    if (analytic_wall_velocity(c, mu) < v_min) v_min = analytic_wall_velocity(c, mu), mu_at_min = mu;
  }
  const double v_s = analytic_wall_velocity(c, mu_s + 1e-12);
  EXPECT_NEAR(v_s, mu_s * c.bottom.fluidity * c.thickness, 1e-6 * v_s);
  EXPECT_NEAR(analytic_wall_velocity(c, mu_s - 1e-12), v_s, 1e-6 * v_s);  // continuous across mu_s
  ASSERT_LT(v_min, v_s);
  const double v3 = 0.5 * (v_min + v_s);
  const SteadyProfile q = solve_steady_rate(c, v3, ModelSpec{});
  ASSERT_EQ(q.status, SolveStatus::converged) << q.message;
  EXPECT_EQ(q.roots, 3);
  ASSERT_EQ(q.branches.size(), 3u);
  EXPECT_LT(q.branches[0], mu_s);
  EXPECT_GT(q.branches[1], mu_s);
  EXPECT_LT(q.branches[1], mu_at_min);
  EXPECT_GT(q.branches[2], mu_at_min);
  for (double mu : q.branches) EXPECT_NEAR(analytic_wall_velocity(c, mu) / v3, 1.0, 1e-9) << mu;
  EXPECT_NEAR(q.friction, q.branches[2], 1e-3 * q.branches[2]);
  // Below the minimum only the creeping root is left: one branch, below mu_s, and the solver
  // returns it (a wall-fed creep of a layer below yield) instead of failing.
  const double v1 = 0.5 * v_min;
  const SteadyProfile r = solve_steady_rate(c, v1, ModelSpec{});
  ASSERT_EQ(r.roots, 1);
  EXPECT_LT(r.branches[0], mu_s);
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  EXPECT_NEAR(r.wall_velocity, v1, 1e-9 * v1);
  EXPECT_NEAR(r.friction, r.branches[0], 1e-3 * r.branches[0]);
}

TEST(SteadySolver, FailureReportsTheSundialsFlagAndNeverNaN) {
  Column c = ngf_column(128);
  ModelSpec spec;
  spec.max_iterations = 1;
  spec.residual_tolerance = 1e-30;
  const SteadyProfile p = solve_steady_rate(c, 2e-3, spec);
  EXPECT_EQ(p.status, SolveStatus::failed);
  EXPECT_NE(p.message.find("SUNDIALS flag"), std::string::npos) << p.message;
  EXPECT_NE(p.message.find("Newton iterations"), std::string::npos);
  // A failed solve returns no profile at all (the CLI then writes no file): nothing to be NaN.
  EXPECT_TRUE(p.velocity.empty() && p.fluidity.empty() && p.y.empty()) << p.velocity.size() << " values";
  EXPECT_TRUE(std::isfinite(p.friction));
}

}  // namespace
TEST(SteadySolver, RateJacobianStaysInItsBandWithWallFluidityRatios) {
  // The band solver keeps entries within 3 of the diagonal; KINSOL's grouped difference
  // quotients credit anything farther to a wrong column. Perturb every unknown of a random
  // state in turn: only rows within the band may change. (With a wall fluidity ratio the
  // top wall's ghost once read mu from u[1], 3n - 4 columns away.)
  Column c = ngf_column(16);
  c.bottom.fluidity_ratio = 2.0;
  c.top.fluidity_ratio = 0.5;
  const int n = c.cells, size = 3 * n;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  std::vector<double> u(size), f0(size), f1(size);
  for (int j = 0; j < n; ++j)
    u[3 * j] = 1e-3 * unit(rng), u[3 * j + 1] = 0.28 + 0.05 * unit(rng), u[3 * j + 2] = 1e-3 * j;
  steady_rate_residual(c, 1e-2, u.data(), f0.data());
  int outside = 0;
  for (int col = 0; col < size; ++col) {
    std::vector<double> v = u;
    v[col] *= 1.0 + 1e-6;
    steady_rate_residual(c, 1e-2, v.data(), f1.data());
    for (int row = 0; row < size; ++row)
      if (std::abs(row - col) > 3 && f1[row] != f0[row]) ++outside, ADD_FAILURE() << "row " << row << " col " << col;
  }
  EXPECT_EQ(outside, 0);
}

TEST(SteadySolver, AStalledNewtonIsNotConverged) {
  // A tolerance below the round-off floor (~1e-15 here): KINSOL stops with a step below its
  // step tolerance (flag 2 >= 0) at a residual above the tolerance. That is a failure (the
  // fall-back attempts then fail too, and the message names the last flag).
  Column c = ngf_column(128);
  ModelSpec spec;
  spec.residual_tolerance = 1e-16;
  const SteadyProfile p = solve_steady_rate(c, 1e-2, spec);
  EXPECT_EQ(p.status, SolveStatus::failed);
  EXPECT_GT(p.residual_norm, spec.residual_tolerance);
  EXPECT_NE(p.message.find("SUNDIALS flag"), std::string::npos) << p.message;
  spec.residual_tolerance = 1e-12;  // reachable: converged, and the residual meets it
  const SteadyProfile q = solve_steady_rate(c, 1e-2, spec);
  ASSERT_EQ(q.status, SolveStatus::converged) << q.message;
  EXPECT_LE(q.residual_norm, 1e-12);
}

}  // namespace gouge::continuum
