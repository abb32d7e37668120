// The exact Jacobians (dual numbers through the residual code) against central difference
// quotients of the same residuals, on random states of every residual variant; their band; and
// solves with either Jacobian giving the same answer.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "continuum/steady_solver.hpp"
#include "continuum/transient_solver.hpp"
#include "test_columns.hpp"

namespace gouge::continuum {
namespace {

using Residual = std::function<void(const double*, double*)>;

/// Central difference quotient dF/dx (dense, row-major), step 1e-6 of each unknown's scale.
std::vector<double> difference_quotient(const Residual& f, std::vector<double> x, const std::vector<double>& scale) {
  const std::size_t n = x.size();
  std::vector<double> J(n * n), plus(n), minus(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double step = 1e-6 * scale[k], x0 = x[k];
    x[k] = x0 + step;
    f(x.data(), plus.data());
    x[k] = x0 - step;
    f(x.data(), minus.data());
    x[k] = x0;
    for (std::size_t r = 0; r < n; ++r) J[r * n + k] = (plus[r] - minus[r]) / (2.0 * step);
  }
  return J;
}

/// Largest |J_exact - J_dq| relative to the largest entry of its row. A central difference of
/// step 1e-6 x scale has truncation error ~1e-12 and round-off ~1e-10 relative; 1e-6 (the
/// agreement asked of the exact Jacobian) leaves four orders for curvature of the laws.
double worst_row_relative(const std::vector<double>& exact, const std::vector<double>& dq, std::size_t n,
                          std::string* where) {
  double worst = 0;
  for (std::size_t r = 0; r < n; ++r) {
    double row = 0;
    for (std::size_t k = 0; k < n; ++k) row = std::max(row, std::abs(dq[r * n + k]));
    if (row == 0) continue;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = std::abs(exact[r * n + k] - dq[r * n + k]) / row;
      if (d > worst) worst = d, *where = "row " + std::to_string(r) + " col " + std::to_string(k);
    }
  }
  return worst;
}

/// Columns that differ from the test column: each wall law, both fluidity forms, the
/// localizing law's barrier and Eq. 6's shift.
std::vector<std::pair<std::string, Column>> variants() {
  std::vector<std::pair<std::string, Column>> out;
  Column c = testing::ngf_column(12, 24.0);
  out.emplace_back("kamrin_koval dirichlet", c);
  Column ratio = c;
  ratio.bottom.fluidity_ratio = 2.0;
  ratio.top.fluidity_ratio = 0.5;
  out.emplace_back("wall fluidity ratios", ratio);
  Column robin = c;
  robin.bottom.kind = WallKind::robin;
  robin.bottom.robin_length = 2.0;
  robin.top.kind = WallKind::neumann;
  robin.top.wall_friction = 0.3;
  out.emplace_back("robin and neumann walls", robin);
  Column hk = c;
  hk.form = FluidityForm::henann_kamrin;
  hk.alpha = 0.4;
  out.emplace_back("henann_kamrin", hk);
  ModelSpec localizing;
  localizing.kind = ModelKind::localizing;
  Column barrier = c;
  barrier.law = local_law(Laws{}, localizing);
  barrier.form = FluidityForm::henann_kamrin;
  out.emplace_back("localizing barrier", barrier);
  ModelSpec eq6;
  eq6.local_law = LocalRheology::eq6;
  Column shifted = c;
  shifted.law = local_law(Laws{}, eq6);
  shifted.alpha = 0.45;
  out.emplace_back("eq6 shift", shifted);
  return out;
}

TEST(ExactJacobian, SteadyStressMatchesDifferenceQuotients) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  for (const auto& variant : variants()) {  // (no structured bindings: lambdas capture them only from C++20)
    const std::string& name = variant.first;
    const Column& c = variant.second;
    for (double mu : {0.22, 0.29, 0.36}) {
      std::vector<double> g(c.cells), scale(c.cells, 1e-4);
      for (auto& x : g) x = 1e-4 * unit(rng);
      const std::vector<double> exact = steady_stress_jacobian(c, mu, g.data());
      const auto dq =
          difference_quotient([&](const double* x, double* f) { steady_stress_residual(c, mu, x, f); }, g, scale);
      std::string where;
      EXPECT_LT(worst_row_relative(exact, dq, g.size(), &where), 1e-6) << name << " mu " << mu << " at " << where;
    }
  }
}

TEST(ExactJacobian, SteadyRateMatchesDifferenceQuotients) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  const double V = 1e-2;
  for (const auto& variant : variants()) {  // (no structured bindings: lambdas capture them only from C++20)
    const std::string& name = variant.first;
    const Column& c = variant.second;
    const int n = c.cells;
    std::vector<double> u(3 * n), scale(3 * n);
    for (int j = 0; j < n; ++j) {
      u[3 * j] = 1e-3 * unit(rng), scale[3 * j] = 1e-3;
      u[3 * j + 1] = 0.25 + 0.1 * unit(rng), scale[3 * j + 1] = 0.3;
      u[3 * j + 2] = V * (j + unit(rng)) / n, scale[3 * j + 2] = V;
    }
    const std::vector<double> exact = steady_rate_jacobian(c, V, u.data());
    const auto dq =
        difference_quotient([&](const double* x, double* f) { steady_rate_residual(c, V, x, f); }, u, scale);
    std::string where;
    EXPECT_LT(worst_row_relative(exact, dq, u.size(), &where), 1e-6) << name << " at " << where;
  }
}

/// A random transient state: friction 0.26-0.41, fluidity ~1e-3, porosity 0.186-0.196,
/// velocities rising with height, random time derivatives; unknowns per cell (mu, g, phi, v).
void random_transient_state(const Column& c, std::mt19937_64& rng, std::vector<double>& y, std::vector<double>& yp,
                            std::vector<double>& scale) {
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  const long size = transient_size(c);
  y.assign(size, 0.0), yp.assign(size, 0.0), scale.assign(size, 1.0);
  for (int j = 0; j < c.cells; ++j) {
    double* x = &y[4 * j];
    double* s = &scale[4 * j];
    x[0] = 0.26 + 0.1 * unit(rng), s[0] = 0.3;
    x[1] = 1e-3 * unit(rng), s[1] = 1e-3;
    x[2] = 0.186 + 0.01 * unit(rng), s[2] = 0.19;
    x[3] = 1e-2 * (j + unit(rng)) / c.cells, s[3] = 1e-2;
    for (int k = 0; k < 4; ++k) yp[4 * j + k] = 1e-3 * s[k] * (unit(rng) - 1.0);
  }
  y[size - 1] = 3.0, scale[size - 1] = 3.0;
  yp[size - 1] = 1e-2;
}

TEST(ExactJacobian, TransientIterationMatrixMatchesDifferenceQuotients) {
  std::mt19937_64 rng(13);
  const double cj = 7.5, t = 40.0;
  for (const auto& variant : variants()) {  // (no structured bindings: lambdas capture them only from C++20)
    const std::string& name = variant.first;
    const Column& c = variant.second;
    TransientOptions rate, stress, quasistatic;
    rate.wall_velocity = 1e-2;
    stress.drive = quasistatic.drive = Drive::stress;
    stress.shear_stress = quasistatic.shear_stress = 0.3 * c.normal_stress;
    quasistatic.inertia = false;
    TransientOptions rigid = rate;
    rigid.dilatancy = false;
    for (const auto& case_ : {std::pair{"rate", rate}, std::pair{"stress", stress},
                              std::pair{"quasistatic", quasistatic}, std::pair{"no dilatancy", rigid}}) {
      const char* drive = case_.first;
      const TransientOptions& o = case_.second;
      const ModelSpec spec;
      std::vector<double> y, yp, scale;
      random_transient_state(c, rng, y, yp, scale);
      const std::vector<double> exact = transient_jacobian(c, spec, o, t, cj, y.data(), yp.data());
      // dF/dy + cj dF/dy': difference quotients in y and in y' summed.
      const auto dy = difference_quotient(
          [&](const double* x, double* f) { transient_residual(c, spec, o, t, x, yp.data(), f); }, y, scale);
      const auto dyp = difference_quotient(
          [&](const double* x, double* f) { transient_residual(c, spec, o, t, y.data(), x, f); }, yp, scale);
      std::vector<double> dq(dy.size());
      for (std::size_t k = 0; k < dq.size(); ++k) dq[k] = dy[k] + cj * dyp[k];
      std::string where;
      EXPECT_LT(worst_row_relative(exact, dq, y.size(), &where), 1e-6) << name << ", " << drive << " at " << where;
      // The band the solver allocates (3 below, 6 above the diagonal) holds every entry.
      const long n = static_cast<long>(y.size());
      for (long r = 0; r < n; ++r)
        for (long k = 0; k < n; ++k)
          if ((k - r > 6 || r - k > 3) && dq[r * n + k] != 0.0)
            ADD_FAILURE() << name << ", " << drive << ": entry outside the band at row " << r << " col " << k;
    }
  }
}

TEST(ExactJacobian, SolvesAgreeWithTheDifferenceQuotientJacobian) {
  Column c = testing::ngf_column(64, 24.0);
  ModelSpec exact, dq;
  dq.exact_jacobian = false;
  // Steady: both Newton iterations converge to the same root; 1e-9 is far above the residual
  // tolerance's effect (1e-10 scaled) and far below any physical difference.
  const SteadyProfile a = solve_steady_rate(c, 1e-2, exact), b = solve_steady_rate(c, 1e-2, dq);
  ASSERT_EQ(a.status, SolveStatus::converged) << a.message;
  ASSERT_EQ(b.status, SolveStatus::converged) << b.message;
  EXPECT_NEAR(a.friction, b.friction, 1e-9);
  EXPECT_LE(a.iterations, b.iterations);  // exact Newton needs no more steps than approximate Newton
  // Transient start-up: the two integrations take different steps; each is within IDA's
  // tolerance (1e-6 relative) of the true solution, so their frictions agree to ~1e-6.
  TransientOptions o;
  o.wall_velocity = 1e-2;
  const TransientResult p = solve_transient(c, exact, o), q = solve_transient(c, dq, o);
  ASSERT_NE(p.state, TransientState::failed) << p.message;
  ASSERT_NE(q.state, TransientState::failed) << q.message;
  EXPECT_NEAR(p.final_profile.friction, q.final_profile.friction, 1e-6 * q.final_profile.friction);
}

}  // namespace
}  // namespace gouge::continuum
