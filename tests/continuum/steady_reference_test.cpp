// The steady solvers' answers against those recorded with commit 269a853 (the solvers as they
// were before their own vectors, linear solvers and workspaces): every way of solving the same
// discrete equations must give the same state to 1e-10 relative, the residual tolerance's
// order (model.residual_tolerance = 1e-10 on the scaled residual). Run with
// GOUGE_RECORD_STEADY=1 to print the table from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "continuum/steady_solver.hpp"
#include "test_columns.hpp"

namespace gouge::continuum {
namespace {

struct Case {
  std::string name;
  bool rate;  ///< RBC (drive = V) or SBC (drive = mu)
  double drive;
  Column column;
};

Column with_cells(Column c, int cells) {
  c.cells = cells;
  return c;
}

std::vector<Case> cases() {
  const Column base = testing::ngf_column(64, 96.0);
  std::vector<Case> out;
  for (int n : {16, 64, 256, 1024}) out.push_back({"sbc_kk_" + std::to_string(n), false, 0.30, with_cells(base, n)});
  for (int n : {16, 64, 256, 1024}) out.push_back({"rbc_kk_" + std::to_string(n), true, 1e-2, with_cells(base, n)});
  out.push_back({"sbc_below_yield", false, 0.25, base});
  out.push_back({"rbc_slow", true, 1e-4, base});
  Column hk = base;
  hk.form = FluidityForm::henann_kamrin;
  out.push_back({"sbc_hk", false, 0.30, hk});
  out.push_back({"rbc_hk", true, 1e-2, hk});
  Column robin = base;
  robin.bottom.kind = robin.top.kind = WallKind::robin;
  robin.bottom.robin_length = 2.0;
  robin.top.robin_length = 0.5;
  out.push_back({"sbc_robin", false, 0.31, robin});
  out.push_back({"rbc_robin", true, 3e-3, robin});
  Column ratio = base;
  ratio.bottom.fluidity_ratio = 0.5;
  ratio.top.fluidity_ratio = 2.0;
  out.push_back({"sbc_ratio", false, 0.29, ratio});
  out.push_back({"rbc_ratio", true, 1e-2, ratio});
  Column wall_mu = base;
  wall_mu.bottom.wall_friction = wall_mu.top.wall_friction = 0.27;
  out.push_back({"rbc_wall_friction", true, 1e-2, wall_mu});
  Column neumann = base;
  neumann.bottom.kind = WallKind::neumann;
  out.push_back({"rbc_neumann_bottom", true, 1e-2, neumann});
  Column eq6 = base;
  eq6.law.sbc_shift = 0.17;
  out.push_back({"sbc_eq6", false, 0.30, eq6});
  Column alpha = base;
  alpha.alpha = 0.4;
  out.push_back({"rbc_alpha_0.4", true, 1e-2, alpha});
  ModelSpec localizing;
  localizing.kind = ModelKind::localizing;
  Column loc = base;
  loc.kind = ModelKind::localizing;
  loc.form = FluidityForm::henann_kamrin;
  loc.law = local_law(Laws{}, localizing);
  out.push_back({"rbc_localizing", true, 1e-3, with_cells(loc, 128)});
  return out;
}

/// What is compared: friction, wall velocity and the fluidity at five cells.
std::vector<double> answer(const SteadyProfile& p) {
  const std::size_t n = p.fluidity.size();
  if (p.status != SolveStatus::converged || n == 0) return {};
  return {p.friction,        p.wall_velocity,   p.fluidity[0],    p.fluidity[n / 3],
          p.fluidity[n / 2], p.fluidity[n - 1], p.velocity[n / 2]};
}

struct Recorded {
  const char* name;
  std::vector<double> values;
};

// Recorded with commit 269a853 (GOUGE_RECORD_STEADY=1).
const std::vector<Recorded>& recorded() {
  static const std::vector<Recorded> table = {
#include "steady_reference.inc"
  };
  return table;
}

TEST(SteadyReference, EverySolveGivesTheRecordedStateTo1e10) {
  const bool record = std::getenv("GOUGE_RECORD_STEADY") != nullptr;
  const auto all = cases();
  ASSERT_TRUE(record || all.size() == recorded().size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Case& c = all[k];
    const SteadyProfile p = c.rate ? solve_steady_rate(c.column, c.drive, ModelSpec{})
                                   : solve_steady_stress(c.column, c.drive, ModelSpec{});
    const std::vector<double> got = answer(p);
    if (record) {
      std::printf("      {\"%s\", {", c.name.c_str());
      for (std::size_t i = 0; i < got.size(); ++i) std::printf("%s%.17g", i ? ", " : "", got[i]);
      std::printf("}},\n");
      continue;
    }
    const Recorded& r = recorded()[k];
    ASSERT_EQ(c.name, r.name);
    ASSERT_EQ(got.size(), r.values.size()) << c.name << ": " << p.message;
    // 1e-10 of the value, or of the case's own largest fluidity for the small ones.
    const double scale = std::max(std::abs(r.values[2]), std::abs(r.values[4]));
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double tolerance = 1e-10 * std::max(std::abs(r.values[i]), i >= 2 && i <= 5 ? scale : 0.0);
      EXPECT_NEAR(got[i], r.values[i], tolerance) << c.name << " value " << i;
    }
  }
}

}  // namespace
}  // namespace gouge::continuum
