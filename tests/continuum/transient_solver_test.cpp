// IDA transients: long-time limit equals the KINSOL steady state, independence of t_g,
// linear stability of g = 0, flow cessation, the constant-stress approach at momentum diffusion's rate,
// and localization with a non-monotonic law.
#include "continuum/transient_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_columns.hpp"

namespace gouge::continuum {
namespace {

Column column(int cells, double H = 24.0) { return testing::ngf_column(cells, H); }

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b, double scale) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]) / scale);
  return d;
}

TEST(TransientSolver, LongTimeLimitIsTheSteadyStateAndIndependentOfFluidityTime) {
  for (FluidityForm form : {FluidityForm::kamrin_koval, FluidityForm::henann_kamrin}) {
    Column c = column(64);
    c.form = form;
    const double V = 5e-3;
    ModelSpec spec;
    const SteadyProfile steady = solve_steady_rate(c, V, spec);
    ASSERT_EQ(steady.status, SolveStatus::converged) << steady.message;
    TransientOptions o;
    o.wall_velocity = V;
    o.dilatancy = false;  // fixed geometry: the same discrete problem as KINSOL's
    spec.end_strain = 200.0;
    for (double t_g : {0.5, 5.0}) {
      spec.fluidity_time = t_g;
      const TransientResult r = solve_transient(c, spec, o);
      ASSERT_EQ(r.state, TransientState::steady) << r.message;
      // Steady when v changes by < 1e-7 per output (12% of t): friction and profiles agree
      // with Newton's to 1e-5 relative (IDA tolerance 1e-6 and the steadiness threshold).
      EXPECT_NEAR(r.final_profile.friction / steady.friction, 1.0, 1e-5) << "t_g " << t_g;
      EXPECT_LT(max_relative_difference(r.final_profile.velocity, steady.velocity, V), 1e-5);
      EXPECT_LT(max_relative_difference(r.final_profile.fluidity, steady.fluidity, steady.fluidity[0]), 1e-4);
    }
  }
}

TEST(TransientSolver, DilatancyThickensTheLayerToTheSteadyPorosity) {
  Column c = column(64);
  const double V = 5e-3;
  ModelSpec spec;
  spec.end_strain = 200.0;
  TransientOptions o;
  o.wall_velocity = V;
  const TransientResult r = solve_transient(c, spec, o);
  ASSERT_NE(r.state, TransientState::failed) << r.message;
  // Final porosity in the middle equals Eq. 8 at the local inertial number (relaxed).
  const int mid = c.cells / 2;
  const double I = inertial_number_of(r.final_profile.shear_rate[mid], c.normal_stress);
  EXPECT_NEAR(r.final_profile.porosity[mid], porosity(c.law.dilatancy, I), 1e-6);
  // Thickness follows solid conservation: H = sum h0 (1 - phi0) / (1 - phi).
  EXPECT_GT(r.thickness.back(), c.thickness);
  // KINSOL on the final thickness agrees with IDA's friction (non-uniform cells: O(h^2), 1e-3).
  Column thick = c;
  thick.thickness = r.thickness.back();
  const SteadyProfile s = solve_steady_rate(thick, V, spec);
  EXPECT_NEAR(r.final_profile.friction / s.friction, 1.0, 1e-3);
}

TEST(TransientSolver, ZeroFluidityIsUnstableIffMuMinusMuSExceedsThreshold) {
  // Henann-Kamrin form, g = 0 at both walls, SBC with quasistatic momentum (uniform stress):
  // a small seed grows iff mu - mu_s > (pi A d / H)^2 (the lowest sine mode of
  // t_g g' = A^2 g'' + (mu - mu_s) g).
  Column c = column(64, 12.0);
  c.form = FluidityForm::henann_kamrin;
  c.bottom.fluidity = c.top.fluidity = 0.0;
  const double threshold = std::pow(units::pi * c.amplitude / c.thickness, 2);
  ModelSpec spec;
  for (double factor : {0.8, 1.25}) {
    const double mu = c.law.friction.mu_qs + factor * threshold;
    TransientOptions o;
    o.drive = Drive::stress;
    o.shear_stress = mu * c.normal_stress;
    o.initial_fluidity = 1e-8;
    o.dilatancy = false;
    o.inertia = false;
    o.max_time = 2e4 * std::sqrt(units::grain_density / c.normal_stress);
    const TransientResult r = solve_transient(c, spec, o);
    ASSERT_NE(r.state, TransientState::failed) << r.message;
    const double g_mid = r.final_profile.fluidity[c.cells / 2];
    if (factor < 1)
      EXPECT_LT(g_mid, 1e-8) << "stable below threshold";
    else
      EXPECT_GT(g_mid, 1e-6) << "unstable above threshold";
  }
}

TEST(TransientSolver, StressBelowYieldComesToRest) {
  Column c = column(48);
  c.bottom.kind = c.top.kind = WallKind::neumann;
  ModelSpec spec;
  TransientOptions o;
  o.drive = Drive::stress;
  o.shear_stress = 0.24 * c.normal_stress;
  o.initial_fluidity = 1e-3;  // start flowing, then stop
  const TransientResult r = solve_transient(c, spec, o);
  EXPECT_EQ(r.state, TransientState::stopped) << r.message;
  EXPECT_LT(std::abs(r.top_velocity_x.back()), 1e-9 * std::sqrt(c.normal_stress / units::grain_density));
}

TEST(TransientSolver, ConstantStressApproachDecaysOverTheMomentumDiffusionStrain) {
  // Under a constant shear stress the local law's layer reaches its steady flow through the
  // slowest mode of rho (1 - phi) dv/dt = d tau / dy, tau = N mu(I): v = 0 at the bottom, tau
  // fixed at the top, so sin(pi y / 2H), decaying in t_r = 4 H^2 rho (1 - phi) / (pi^2 mu'(I) d
  // sqrt(rho N)). In shear strain (times I sqrt(N / rho) / d) that is
  // g_r = (4 / pi^2) (1 - phi) (H / d)^2 I / mu'(I), whatever N: the DEM's slow drift at constant
  // stress (docs/validation.md, part 4c) is measured against it.
  for (double H : {24.0, 48.0}) {
    Column c = column(64, H);
    c.kind = ModelKind::local;
    const double mu = 0.32;
    const double I = inertial_number_for(c.law.friction, mu);
    const double slope = c.law.friction.a * c.law.friction.b * std::pow(I, c.law.friction.b - 1);
    const double phi = c.law.dilatancy.phi_qs;  // the initial porosity, fixed without dilatancy
    const double expected = 4 / (units::pi * units::pi) * (1 - phi) * H * H * I / slope;
    TransientOptions o;
    o.drive = Drive::stress;
    o.shear_stress = mu * c.normal_stress;
    o.initial_fluidity = 1e-3;
    o.dilatancy = false;
    o.wall_mass = 0.0;  // the mode above has no wall of its own
    o.outputs_per_decade = 200;
    ModelSpec spec;
    // The fluidity's own relaxation lags the law by ~10 t_g (the local source's slope at this mu):
    // 0.5 strain at t_g = 1 inertial time, here made 100 times shorter so that only momentum is left.
    spec.fluidity_time = 0.01;
    const TransientResult r = solve_transient(c, spec, o);
    ASSERT_EQ(r.state, TransientState::steady) << r.message;
    // The late approach: log |V - V_end| / V_end against strain, between 1e-2 (the mode is
    // linear to 1%) and 1e-5 (well above IDA's tolerance 1e-6 and the steadiness threshold).
    const double V_end = r.top_velocity_x.back();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t k = 0; k < r.strain.size(); ++k) {
      const double deviation = std::abs(r.top_velocity_x[k] - V_end) / V_end;
      if (deviation > 1e-2 || deviation < 1e-5) continue;
      const double x = r.strain[k], y = std::log(deviation);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    ASSERT_GE(n, 10) << "too few outputs in the late approach";
    const double rate = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    // The next mode decays 9x faster, the grid's 64 cells move the slowest mode by ~5e-5, the
    // fluidity's lag is ~0.005 strain (0.1% at H = 24) and mu(I) is linear to ~1% over the
    // window's deviations: 2% (measured: -0.9% at H = 24, -0.3% at H = 48).
    EXPECT_NEAR(-1 / rate / expected, 1.0, 0.02) << "H = " << H << ": expected " << expected << " strains";
  }
}

TEST(TransientSolver, ReportsIdaCounters) {
  // IDA evaluates the residual at least once per step (a Newton iteration each) and the
  // Jacobian at least once; failures are counted, not negative. Exact counts depend on the
  // step-size history, so only these bounds are asserted.
  const Column c = column(48);
  TransientOptions o;
  o.wall_velocity = 1e-2;
  const TransientResult r = solve_transient(c, ModelSpec{}, o);
  ASSERT_NE(r.state, TransientState::failed) << r.message;
  EXPECT_GT(r.steps, 10);
  EXPECT_GE(r.residuals, r.steps);
  EXPECT_GE(r.jacobians, 1);
  EXPECT_LE(r.jacobians, r.steps);
  EXPECT_GE(r.error_test_failures, 0);
  EXPECT_GE(r.convergence_failures, 0);
}

// Width of the narrowest window holding 80% of the velocity jump.
double band_width(const SteadyProfile& p, double h) { return narrowest_window(p.y, p.shear_rate, h).width; }

double edge_width(const SteadyProfile& p) { return band_edge_width(p.y, p.shear_rate); }

TEST(TransientSolver, NonMonotonicLawIsIllPosedLocallyAndRegularisedByNgf) {
  // The localizing law (Eq. 5 plus the dilatancy barrier) decreases on (0, I_c). Under RBC at
  // I = I_c / 4 both models shear a band. Its width follows the lever rule (the band sits on
  // the rising branch above I_c) in both; what the local model (A = 0) lacks is a length: its
  // band edge is one cell wide and collapses with the grid, while NGF's edge converges.
  Laws laws;
  ModelSpec spec;
  spec.kind = ModelKind::localizing;
  spec.end_strain = 30.0;
  const double H = 24.0, I = 0.25 * critical_inertial_number(laws);
  const double V = I * H * std::sqrt(1e-4 / units::grain_density);
  std::vector<double> local_edges, ngf_edges, ngf_widths;
  for (int cells : {48, 96, 192}) {
    for (bool nonlocal : {false, true}) {
      spec.cells = cells;
      Column c = make_column(laws, spec, 1e-4, H);
      c.bottom.fluidity = c.top.fluidity = 0.0;
      if (!nonlocal) c.kind = ModelKind::local;  // A = 0, the same law
      TransientOptions o;
      o.wall_velocity = V;
      o.dilatancy = false;
      o.initial_fluidity = 1e-4;
      const TransientResult r = solve_transient(c, spec, o);
      ASSERT_NE(r.state, TransientState::failed) << r.message;
      const double width = band_width(r.final_profile, c.cell_width()), edge = edge_width(r.final_profile);
      std::printf("cells %d %s: band (80%% window) %.3f, edge %.3f, friction %.4f\n", cells, nonlocal ? "ngf" : "local",
                  width, edge, r.final_profile.friction);
      (nonlocal ? ngf_edges : local_edges).push_back(edge);
      if (nonlocal) ngf_widths.push_back(width);
    }
  }
  // Local: the edge scales with h (a cell or two on every grid).
  EXPECT_NEAR(local_edges[0] / local_edges[2], 4.0, 1.5);
  // NGF: edge and band width converge (changes below 2% from 96 to 192 cells).
  EXPECT_NEAR(ngf_edges[2] / ngf_edges[1], 1.0, 0.02);
  EXPECT_NEAR(ngf_widths[2] / ngf_widths[1], 1.0, 0.02);
  EXPECT_LT(ngf_widths[2], 0.7 * H);  // a band: uniform shear would need 0.8 H
}

TEST(SteadyLocalizing, BandBelowCriticalInertialNumberAndNoneAbove) {
  Laws laws;
  ModelSpec spec;
  spec.kind = ModelKind::localizing;
  spec.cells = 384;
  const double H = 96.0, ic = critical_inertial_number(laws);
  for (double ratio : {0.25, 4.0}) {
    Column c = make_column(laws, spec, 1e-4, H);
    c.bottom.fluidity = c.top.fluidity = 0.0;  // neutral walls: a wall fluidity would pin bands to the walls
    const double V = ratio * ic * H * std::sqrt(1e-4 / units::grain_density);
    const SteadyProfile p = solve_steady_rate(c, V, spec);
    ASSERT_EQ(p.status, SolveStatus::converged) << p.message;
    const double share = narrowest_window(p.y, p.shear_rate, c.cell_width()).width / H;
    const double fast = band_fraction(p.shear_rate, V / H);
    std::printf(
        "I/I_c = %.2f: 80%% of the velocity jump within %.3f H, %.3f of H shears faster than V/H, friction %.4f\n",
        ratio, share, fast, p.friction);
    // Band: a minority of the layer carries the shear (lever rule ~ I / I_band); distributed:
    // most of it shears faster than the mean (all but the slower cells at the g = 0 walls).
    if (ratio < 1)
      EXPECT_LT(fast, 0.4);
    else
      EXPECT_GT(fast, 0.6);
  }
}

}  // namespace
TEST(TransientSolver, ARunEndedBeforeSteadyIsNotCalledConverged) {
  // Strain 0.5 from rest: the start-up is far from over. The final profile is kept but marked
  // unsteady, with a message; with a long end strain the same run is steady and converged.
  Column c = column(32);
  ModelSpec spec;
  spec.end_strain = 0.5;
  TransientOptions o;
  o.wall_velocity = 5e-3;
  o.dilatancy = false;
  const TransientResult r = solve_transient(c, spec, o);
  ASSERT_EQ(r.state, TransientState::transient) << r.message;
  EXPECT_EQ(r.final_profile.status, SolveStatus::unsteady);
  EXPECT_NE(r.final_profile.message.find("not steady"), std::string::npos);
  spec.end_strain = 200.0;
  EXPECT_EQ(solve_transient(c, spec, o).final_profile.status, SolveStatus::converged);
}

}  // namespace gouge::continuum
