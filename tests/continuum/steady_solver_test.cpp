// Steady KINSOL solutions against closed forms, convergence order, tails, failures.
#include "continuum/steady_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(SteadySolver, LocalModelGivesLinearProfileAndFrictionOfMeanRate) {
  Column c = ngf_column(64);
  c.kind = ModelKind::local;
  const double V = 2e-3;
  const SteadyProfile p = solve_steady_rate(c, V, ModelSpec{});
  const double I = V / (c.thickness * std::sqrt(c.normal_stress / units::grain_density));
  EXPECT_NEAR(p.friction, friction(c.law.friction, I), 1e-14);
  for (int j = 0; j < c.cells; ++j) EXPECT_NEAR(p.velocity[j], V * p.y[j] / c.thickness, 1e-15);
  EXPECT_NEAR(p.wall_velocity, V, 1e-15);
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
  // Just above mu_s, V(mu) first falls (the wall term) then rises (g_loc): a V between its
  // minimum and V(mu_s+) has two roots; the solver must return the upper, rate-strengthening one.
  const double mu_s = c.law.friction.mu_qs;
  double v_min = 1e300, mu_at_min = mu_s;
  for (int k = 1; k <= 2000; ++k) {
    const double mu = mu_s + 0.05 * k / 2000.0;
    if (analytic_wall_velocity(c, mu) < v_min) v_min = analytic_wall_velocity(c, mu), mu_at_min = mu;
  }
  const double v_s = analytic_wall_velocity(c, mu_s + 1e-12);
  ASSERT_LT(v_min, v_s);
  const SteadyProfile q = solve_steady_rate(c, 0.5 * (v_min + v_s), ModelSpec{});
  ASSERT_EQ(q.status, SolveStatus::converged) << q.message;
  EXPECT_EQ(q.roots, 2);
  EXPECT_GT(q.friction, mu_at_min);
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
  for (double v : p.velocity) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace gouge::continuum
