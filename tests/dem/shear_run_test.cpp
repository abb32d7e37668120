// Shear runs: determinism, flow cessation under SBC below yield, preparation density.
#include "dem/shear_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/measurements.hpp"
#include "test_systems.hpp"

namespace gouge::dem {
namespace {

DemScene tiny_rbc() {
  DemScene scene;
  scene.sample.layer = {12.0, 10.0};
  scene.sample.seed = 7;
  scene.loading.normal_stress = 1e-4;
  scene.loading.inertial_number = 5e-2;
  scene.run.strain = 0.5;
  return scene;
}

TEST(ShearRun, SameSeedGivesBitwiseIdenticalRuns) {
  RunObserver none;
  auto once = [&](std::uint64_t seed) {
    DemScene scene = tiny_rbc();
    scene.sample.seed = seed;
    ShearRun run = start_shear(scene, prepare_sample(scene.sample), 1);
    run_shear(run, none);
    return run;
  };
  const ShearRun a = once(7), b = once(7), c = once(8);
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    EXPECT_EQ(a.series[k].friction_boundary, b.series[k].friction_boundary);
    EXPECT_EQ(a.series[k].porosity, b.series[k].porosity);
  }
  EXPECT_EQ(a.system.grains.x, b.system.grains.x);
  EXPECT_NE(a.system.grains.x, c.system.grains.x);
}

TEST(ShearRun, TwoThreadsGiveTheSameForcesAsOne) {
  // Force sums are ordered differently, so states differ at rounding level and drift apart
  // chaotically later; after 300 steps positions agree to 1e-12.
  DemScene scene = tiny_rbc();
  ShearRun one = start_shear(scene, testing::small_layer(), 1), two = start_shear(scene, testing::small_layer(), 2);
  for (int k = 0; k < 300; ++k) {
    step(one.system);
    step(two.system);
  }
  for (std::size_t i = 0; i < one.system.grains.size(); ++i) {
    EXPECT_NEAR(one.system.grains.x[i], two.system.grains.x[i], 1e-12);
    EXPECT_NEAR(one.system.grains.fx[i], two.system.grains.fx[i], 1e-12);
  }
}

TEST(ShearRun, PersistentTeamStepsEqualSingleSteps) {
  // advance() with a persistent OpenMP team does the same arithmetic in the same order as
  // step() with the same thread count: bit-identical states.
  DemScene scene = tiny_rbc();
  ShearRun a = start_shear(scene, testing::small_layer(), 2), b = start_shear(scene, testing::small_layer(), 2);
  for (int k = 0; k < 300; ++k) step(a.system);
  advance(b.system, 300);
  EXPECT_EQ(a.system.step, b.system.step);
  EXPECT_EQ(a.system.grains.x, b.system.grains.x);
  EXPECT_EQ(a.system.grains.vx, b.system.grains.vx);
  EXPECT_EQ(a.system.list.spring, b.system.list.spring);
  EXPECT_EQ(a.system.top.y, b.system.top.y);
}

TEST(ShearRun, StressBelowYieldStopsCleanly) {
  DemScene scene = tiny_rbc();
  scene.loading.inertial_number.reset();
  scene.loading.mode = LoadingMode::stress;
  scene.loading.stress_ratio = 0.10;  // far below mu_qs = 0.258
  scene.run.strain = 10.0;
  ShearRun run = start_shear(scene, testing::small_layer(), 1);
  RunObserver none;
  run_shear(run, none);
  EXPECT_EQ(run.state, RunState::stopped);
  EXPECT_LT(run.stop_strain, 0.1);
  EXPECT_GT(run.stop_time, 0.0);
  EXPECT_EQ(summarise(run).state, RunState::stopped);
}

TEST(ShearRun, StressRunStartsAtTheGivenInertialNumber) {
  DemScene scene = tiny_rbc();
  scene.loading.inertial_number.reset();
  scene.loading.mode = LoadingMode::stress;
  scene.loading.stress_ratio = 0.30;
  scene.run.initial_inertial_number = 0.04;
  const ShearRun run = start_shear(scene, testing::small_layer(), 1);
  // Eq. 3 at the settled thickness: V = I sqrt(N / rho) H; the profile is linear in y.
  const double expected = units::wall_velocity_for(0.04, run.thickness0, scene.loading.normal_stress);
  EXPECT_NEAR(run.system.top.vx, expected, 1e-12 * expected);
  const auto& g = run.system.grains;
  for (std::size_t i = 0; i < g.free_count; ++i) {
    const double fraction = std::clamp((g.y[i] - run.system.bottom_y) / run.thickness0, 0.0, 1.0);
    ASSERT_NEAR(g.vx[i], expected * fraction, 1e-12 * expected);
  }
  // Giving both start rates is refused, naming the key.
  scene.run.wall_exclusion = 2.0;  // the tiny layer is thinner than the default 2 x 6 d
  scene.run.initial_velocity = 0.01;
  try {
    validate(scene);
    FAIL() << "both start rates accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run.initial_inertial_number"), std::string::npos) << e.what();
  }
}

TEST(Preparation, SampleIsDenseAndRelaxed) {
  const System& s = testing::small_layer(24.0, 16.0);
  // Compaction reaches random close packing (~0.16); the pre-shear brings the sample to
  // the porosity of slow shear, phi_qs = 0.186 (Eq. 8), within the scatter of a small sample
  // (+-0.01 for ~400 grains with 3 d excluded at each wall).
  const double phi = global_porosity(s, 3.0);
  EXPECT_NEAR(phi, 0.186, 0.01);
  EXPECT_NEAR(s.thickness(), 16.0, 2.0);
  EXPECT_LT(s.last_contacts.max_overlap, 1e-3);
}

}  // namespace
}  // namespace gouge::dem
