// The transient solver's answers against those recorded with commit 98e7090 (before the
// back substitution by scaled rows, the band zeroing, the vector powers of the residual and the
// flattened rows): the same equations integrated by IDA at the default tolerances (rtol 1e-6,
// atol 1e-7 of each variable's scale) must give the same series to within a few rtol. Each
// run's own error against the exact solution is about rtol (`gouge bench continuum`: 9.1e-7 at
// rtol 1e-6 on the start-up), so two correct runs differ by about 2 rtol; the test allows 1e-5
// relative (10 rtol) on the top friction and the wall velocity at every output. A change that
// alters the equations (a law, a wall, a row) moves these by far more. Run with
// GOUGE_RECORD_TRANSIENT=1 to print the table from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "continuum/transient_solver.hpp"
#include "test_columns.hpp"

namespace gouge::continuum {
namespace {

struct Case {
  std::string name;
  Column column;
  TransientOptions options;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  Column kk = testing::ngf_column(256, 96.0);
  kk.bottom.fluidity = kk.top.fluidity = 1e-4;
  TransientOptions rate;  // the benchmark's start-up: rest to strain 20 at V = 1e-2
  rate.wall_velocity = 1e-2;
  out.push_back({"rate_kk_256", kk, rate});
  Column hk = testing::ngf_column(64, 48.0);
  hk.form = FluidityForm::henann_kamrin;
  TransientOptions slow;
  slow.wall_velocity = 2e-3;
  out.push_back({"rate_hk_64", hk, slow});
  TransientOptions stress;  // SBC from rest, inertia and a wall mass
  stress.drive = Drive::stress;
  stress.shear_stress = 0.30 * kk.normal_stress;
  stress.max_time = 3000.0 * std::sqrt(units::grain_density / kk.normal_stress);
  out.push_back({"stress_kk_64", testing::ngf_column(64, 48.0), stress});
  TransientOptions fixed = rate;  // no dilatancy: the powers of Eq. 8 unused
  fixed.dilatancy = false;
  out.push_back({"rate_kk_fixed_64", testing::ngf_column(64, 48.0), fixed});
  return out;
}

struct Recorded {
  const char* name;
  std::vector<double> friction, velocity;  // top friction and top wall velocity at every 8th output
};

#include "transient_reference.inc"

/// Every 8th output's top friction and wall velocity, and the last output's.
void sample(const TransientResult& r, std::vector<double>& friction, std::vector<double>& velocity) {
  for (std::size_t k = 0; k < r.time.size(); k += 8) {
    friction.push_back(r.friction_boundary[k]);
    velocity.push_back(r.top_velocity_x[k]);
  }
  friction.push_back(r.friction_boundary.back());
  velocity.push_back(r.top_velocity_x.back());
}

TEST(TransientReference, EveryRunGivesTheRecordedSeriesToTenTimesItsTolerance) {
  const bool print = std::getenv("GOUGE_RECORD_TRANSIENT") != nullptr;
  const std::vector<Case> all = cases();
  ASSERT_EQ(all.size(), std::size(recorded));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    const TransientResult r = solve_transient(c.column, ModelSpec{}, c.options);
    ASSERT_NE(r.state, TransientState::failed) << c.name << ": " << r.message;
    std::vector<double> friction, velocity;
    sample(r, friction, velocity);
    if (print) {
      std::printf("    {\"%s\",\n     {", c.name.c_str());
      for (double v : friction) std::printf("%.17g, ", v);
      std::printf("},\n     {");
      for (double v : velocity) std::printf("%.17g, ", v);
      std::printf("}},\n");
      continue;
    }
    const Recorded& want = recorded[i];
    ASSERT_EQ(c.name, want.name);
    ASSERT_EQ(friction.size(), want.friction.size()) << c.name << ": outputs (steady at another output?)";
    double v_scale = 0.0;
    for (double v : want.velocity) v_scale = std::max(v_scale, std::abs(v));
    for (std::size_t k = 0; k < friction.size(); ++k) {
      EXPECT_NEAR(friction[k], want.friction[k], 1e-5 * std::abs(want.friction[k]) + 1e-12) << c.name << " " << k;
      EXPECT_NEAR(velocity[k], want.velocity[k], 1e-5 * v_scale) << c.name << " " << k;
    }
  }
}

}  // namespace
}  // namespace gouge::continuum
