// Shear runs: determinism, flow cessation under SBC below yield, preparation density.
#include "dem/shear_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/measurements.hpp"
#include "dem/run_summary.hpp"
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
  // The same state stepped on 1 and on 2 threads: force sums are ordered differently, so
  // states differ at rounding level and drift apart chaotically later; after 300 steps
  // positions agree to 1e-12. (Both start from one start_shear: its 20000 settling steps would
  // already amplify the rounding differences to ~1e-11.)
  DemScene scene = tiny_rbc();
  ShearRun one = start_shear(scene, testing::small_layer(), 1), two = one;
  use_threads(two.system, 2);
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

TEST(ShearRun, TimingATeamLeavesItsStepsAsTheyWere) {
  // System::time_team only reads a clock around the team's phases: the same bits as without,
  // and every member's sweeps and barriers timed (the benchmark's diagnosis).
  DemScene scene = tiny_rbc();
  ShearRun a = start_shear(scene, testing::small_layer(), 2), b = start_shear(scene, testing::small_layer(), 2);
  b.system.time_team = true;
  advance(a.system, 300);
  advance(b.system, 300);
  EXPECT_EQ(a.system.grains.x, b.system.grains.x);
  EXPECT_EQ(a.system.grains.vx, b.system.grains.vx);
  EXPECT_EQ(a.system.list.spring, b.system.list.spring);
  EXPECT_TRUE(a.system.team_times.member.empty());
  ASSERT_EQ(b.system.team_times.member.size(), 2u);
  for (const auto& phases : b.system.team_times.member) {
    EXPECT_GT(phases[0], 0.0);  // the sweeps
    for (double seconds : phases) EXPECT_GE(seconds, 0.0);
  }
}

TEST(ShearRun, OneThreadFusedSweepEqualsSingleSteps) {
  // On one thread advance() moves each grain inside the contact sweep as soon as its force is
  // final (contact_forces_then_move); step() computes all forces, then moves. The same
  // arithmetic in the same order: bit-identical states, with both kernels, over rebuilds with a
  // spatial sort at each, on a layer of ~400 grains (two chunks of rows).
  DemScene scene = tiny_rbc();
  scene.sample.layer = {24.0, 16.0};
  std::vector<std::pair<ContactKernel, double>> cases = {{ContactKernel::scalar, 0.0}, {ContactKernel::scalar, 0.05}};
  if (avx512_available()) cases.insert(cases.end(), {{ContactKernel::avx512, 0.0}, {ContactKernel::avx512, 0.05}});
  for (const auto& [kernel, damping] : cases) {  // damping: the preparation's drag, applied in the sweep
    ShearRun a = start_shear(scene, testing::small_layer(24.0, 16.0), 1);
    a.system.workspace.kernel = kernel;
    a.system.background_damping = damping;
    a.system.sort_every = 1;
    a.system.list.skin = 0.05;  // rebuilds every few tens of steps
    ShearRun b = a;
    const std::uint64_t builds = a.system.list.builds;
    for (int k = 0; k < 2000; ++k) step(a.system);
    advance(b.system, 2000);
    ASSERT_GT(b.system.grains.free_count, 256u);  // more than one chunk
    EXPECT_GE(b.system.list.builds - builds, 10u) << "too few rebuilds to test them";
    EXPECT_EQ(a.system.step, b.system.step);
    EXPECT_EQ(a.system.grains.x, b.system.grains.x) << kernel_name(kernel);
    EXPECT_EQ(a.system.grains.vx, b.system.grains.vx) << kernel_name(kernel);
    EXPECT_EQ(a.system.grains.omega, b.system.grains.omega) << kernel_name(kernel);
    EXPECT_EQ(a.system.list.spring, b.system.list.spring) << kernel_name(kernel);
    EXPECT_EQ(a.system.top.y, b.system.top.y) << kernel_name(kernel);
  }
}

TEST(ShearRun, TeamFusedSweepEqualsSingleSteps) {
  // With a team, advance() moves each member's own grains inside its sweep and the bands and
  // walls after the team meets (team_sweep_then_move); step() with the same team computes all
  // forces (team_contact_forces), then moves. The same arithmetic in the same order:
  // bit-identical states, for a team of 2 with both kernels, with and without the drag, and a
  // team of 3, over rebuilds with a spatial sort at each, on a layer where every member has
  // grains of its own beside its band. (Few steps: a team's barriers are slow where the test
  // runner shares the cores.)
  DemScene scene = tiny_rbc();
  scene.sample.layer = {24.0, 16.0};
  struct Case {
    int team;
    ContactKernel kernel;
    double damping;
  };
  std::vector<Case> cases = {{2, ContactKernel::scalar, 0.0}, {2, ContactKernel::scalar, 0.05}};
  if (avx512_available())
    cases.insert(cases.end(), {{2, ContactKernel::avx512, 0.0}, {2, ContactKernel::avx512, 0.05}});
  cases.push_back({3, resolve_kernel(ContactKernel::automatic), 0.05});
  for (const auto& [team, kernel, damping] : cases) {  // damping: the preparation's drag
    ShearRun a = start_shear(scene, testing::small_layer(24.0, 16.0), team);
    a.system.workspace.kernel = kernel;
    a.system.background_damping = damping;
    a.system.sort_every = 1;
    a.system.list.skin = 0.05;  // rebuilds every few tens of steps
    ShearRun b = a;
    const TeamGrains split = team_grains(b.system.list, b.system.grains.free_count);
    for (int m = 1; m < team; ++m) {
      const auto mine = static_cast<std::size_t>(m);
      ASSERT_LT(split.band_begin[mine], split.own_begin[mine]) << "member " << m << ": no band";
      ASSERT_LT(split.own_begin[mine], split.own_end[mine]) << "member " << m << ": no grains of its own";
    }
    const std::uint64_t builds = a.system.list.builds;
    for (int k = 0; k < 500; ++k) step(a.system);
    advance(b.system, 200);  // two calls: the second starts with a first half kick again
    advance(b.system, 300);
    EXPECT_GE(b.system.list.builds - builds, 5u) << "too few rebuilds to test them";
    const std::string what = std::to_string(team) + " threads, " + kernel_name(kernel);
    EXPECT_EQ(a.system.step, b.system.step);
    EXPECT_EQ(a.system.grains.x, b.system.grains.x) << what;
    EXPECT_EQ(a.system.grains.vx, b.system.grains.vx) << what;
    EXPECT_EQ(a.system.grains.omega, b.system.grains.omega) << what;
    EXPECT_EQ(a.system.grains.fx, b.system.grains.fx) << what;
    EXPECT_EQ(a.system.list.spring, b.system.list.spring) << what;
    EXPECT_EQ(a.system.top.y, b.system.top.y) << what;
    EXPECT_EQ(a.system.top.vx, b.system.top.vx) << what;
  }
}

TEST(ShearRun, TwoThreadsAdvanceEqualsSingleSteps) {
  // The short case of the test above, for the ThreadSanitizer run (scripts/sanitize.sh runs
  // the TwoThreads* tests): a team of two, the drag on, a few rebuilds with a spatial sort.
  DemScene scene = tiny_rbc();
  scene.sample.layer = {24.0, 16.0};
  ShearRun a = start_shear(scene, testing::small_layer(24.0, 16.0), 2);
  a.system.background_damping = 0.05;
  a.system.sort_every = 1;
  a.system.list.skin = 0.05;
  ShearRun b = a;
  const std::uint64_t builds = a.system.list.builds;
  for (int k = 0; k < 200; ++k) step(a.system);
  advance(b.system, 200);
  EXPECT_GE(b.system.list.builds - builds, 2u) << "no rebuild inside the team's steps";
  EXPECT_EQ(a.system.grains.x, b.system.grains.x);
  EXPECT_EQ(a.system.grains.vx, b.system.grains.vx);
  EXPECT_EQ(a.system.grains.fx, b.system.grains.fx);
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
  const RunSummary summary = summarise(run);
  EXPECT_EQ(summary.state, RunState::stopped);
  // Its statistics come from the flowing part only: every kept sample lies before the stop
  // window began.
  const double window = scene.run.stop_window * std::sqrt(units::grain_density / scene.loading.normal_stress);
  EXPECT_LE(summary.flowing_end_time, run.stop_time - window + 1e-9);
}

TEST(ShearRun, SnapshotsAreUniformInTimeUnderStress) {
  // An SBC run accelerating from rest: its snapshots are every snapshot_samples samples of
  // 0.5 t_i each, equally spaced in time however fast the layer goes (strain-spaced snapshots
  // would crowd where it flows fast).
  DemScene scene = tiny_rbc();
  scene.loading.inertial_number.reset();
  scene.loading.mode = LoadingMode::stress;
  scene.loading.stress_ratio = 0.45;
  scene.run.initial_inertial_number = 0.05;
  scene.run.snapshot_every = 0.05;
  scene.run.strain = 1.0;
  ShearRun run = start_shear(scene, testing::small_layer(), 1);
  RunObserver none;
  run_shear(run, none);
  ASSERT_GE(run.snapshots.time.size(), 5u);
  EXPECT_EQ(snapshot_samples(scene), 2u);  // 0.05 / (0.5 x 0.05)
  const double spacing = static_cast<double>(snapshot_samples(scene) * run.sample_interval) * run.system.dt;
  for (std::size_t k = 1; k < run.snapshots.time.size(); ++k)
    EXPECT_NEAR(run.snapshots.time[k] - run.snapshots.time[k - 1], spacing, 1e-6 * spacing);
  // RBC: the same strain spacing as before, which is uniform in time there.
  EXPECT_EQ(snapshot_samples(tiny_rbc()), 50u);  // 0.25 / 0.005
}

TEST(ShearRun, UntilSteadyExtendsARunInChunksAndStopsWhenSteadyOrAtTheCap) {
  // RBC at I = 5e-2 on the tiny layer: 0.5 strain is too short to be steady; with
  // run.until_steady the run goes on in chunks of 0.25 strain until the verdict says steady
  // or run.max_strain = 3 is reached. It ends at a chunk boundary (within one sample), and its
  // final state is the verdict's.
  DemScene scene = tiny_rbc();
  RunObserver none;
  ShearRun plain = start_shear(scene, testing::small_layer(), 1);
  ShearRun extended = plain;
  run_shear(plain, none);
  EXPECT_EQ(summarise(plain).state, RunState::transient);
  extended.scene.run.until_steady = true;
  extended.scene.run.max_strain = 3.0;
  run_shear(extended, none);
  const double end = extended.strain();
  EXPECT_GT(end, plain.strain() + 0.2);
  const double chunks = (end - 0.5) / 0.25;
  EXPECT_NEAR(chunks, std::round(chunks), 0.1) << end;  // one sample is 0.005 strain = 0.02 chunk
  const RunSummary s = summarise(extended);
  if (end < 3.0 - 0.01) {
    EXPECT_EQ(s.state, RunState::steady) << s.reason;
  } else {
    EXPECT_EQ(s.state, RunState::transient);
  }
  // The part both runs share is the same run, bit for bit.
  ASSERT_GT(extended.series.size(), plain.series.size());
  for (std::size_t k = 0; k < plain.series.size(); ++k)
    EXPECT_EQ(extended.series[k].porosity, plain.series[k].porosity);
}

TEST(ShearRun, StressRunStartsAtTheGivenInertialNumber) {
  DemScene scene = tiny_rbc();
  scene.loading.inertial_number.reset();
  scene.loading.mode = LoadingMode::stress;
  scene.loading.stress_ratio = 0.30;
  scene.run.initial_inertial_number = 0.04;
  const ShearRun run = start_shear(scene, testing::small_layer(), 1);
  // Eq. 3 at the settled thickness: V = I sqrt(N / rho) H; the profile is linear in y.
  // Written out, not through units::wall_velocity_for: rho = 4/pi for unit disks.
  const double expected = 0.04 * std::sqrt(scene.loading.normal_stress / (4.0 / M_PI)) * run.thickness0;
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
  // The paper's dense start: compaction reaches random close packing (~0.16), the pre-shear
  // the critical state of I = 1e-2 (~0.190), and the slow pre-shear down to I = 1e-3 brings the
  // sample to gouge's phi_qs = 0.1865 within 0.003 (L = 48, H = 24: 1100 grains, 48 x 12 d
  // measured; its porosity scatters by ~0.001 between seeds, measured 0.1864 and 0.1866).
  const System& s = testing::small_layer(48.0, 24.0, 1);
  EXPECT_NEAR(prepared_porosity(s), 0.1865, 0.003);
  EXPECT_NEAR(s.thickness(), 24.0, 2.0);
  EXPECT_LT(s.last_contacts.max_overlap, 1e-3);  // relaxed: overlaps of the static load only
}

TEST(ShearRun, AdoptedSampleKeepsEverySpring) {
  // The prepared sample's contacts carry springs from its frictional settling; taking it over
  // for a run (another skin, thread split, the forces recomputed) keeps each of them exactly.
  DemScene scene = tiny_rbc();
  scene.run.skin = 0.5;
  const System& sample = testing::small_layer();
  const auto before = testing::springs_of(sample);
  ASSERT_GT(before.size(), 20u);
  for (int threads : {1, 2}) EXPECT_EQ(testing::springs_of(adopt_sample(scene, sample, threads)), before) << threads;
}

TEST(ShearRun, ProfileSlabsFollowTheWalls) {
  // A layer dilated by 3 d after the start (grains and top wall moved up in proportion): the
  // sampled profile equals one binned afresh between the walls where they are now; the slabs
  // end at the top wall and hold every grain (solid fractions as at the start, within the
  // dilation's dilution).
  DemScene scene = tiny_rbc();
  ShearRun run = start_shear(scene, testing::small_layer(), 1);
  System& s = run.system;
  const double h0 = s.thickness(), stretch = (h0 + 3.0) / h0;
  for (std::size_t i = 0; i < s.grains.free_count; ++i)
    s.grains.y[i] = s.bottom_y + stretch * (s.grains.y[i] - s.bottom_y);
  s.top.y = s.bottom_y + stretch * h0;
  initialise_forces(s);
  ContactRecord record;
  step(s, &record);
  const SlabSample sampled = sample_profiles(run, record);
  const SlabGrid fresh = slab_grid_between_walls(s, run.grid.count);
  EXPECT_NEAR(fresh.bottom + fresh.count * fresh.width, s.top.y, 1e-12);
  const SlabSample expected = measure_slabs(s, fresh, record);
  ASSERT_EQ(sampled.solid_area.size(), expected.solid_area.size());
  double free_area = 0.0, grains_area = 0.0;
  for (std::size_t k = 0; k < expected.solid_area.size(); ++k) {
    EXPECT_EQ(sampled.solid_area[k], expected.solid_area[k]) << k;
    EXPECT_EQ(sampled.stress_xy[k], expected.stress_xy[k]) << k;
    free_area += sampled.free_area[k];
  }
  for (std::size_t i = 0; i < s.grains.free_count; ++i)
    grains_area += units::pi * s.grains.radius[i] * s.grains.radius[i];
  EXPECT_NEAR(free_area, grains_area, 1e-9 * grains_area);  // no grain falls outside the slabs
  // The block's porosity per slab uses each sample's own slab area.
  const double slab_area = s.box.length * fresh.width;
  EXPECT_NEAR(run.blocks.back().solid_fraction.back(), expected.solid_area.back() / slab_area, 1e-15);
}

TEST(ShearRun, SummaryProfileLiesBetweenTheWalls) {
  RunObserver none;
  DemScene scene = tiny_rbc();
  scene.loading.inertial_number = 0.2;  // fast shear: the layer dilates
  scene.run.strain = 2.0;
  ShearRun run = start_shear(scene, testing::small_layer(), 1);
  run_shear(run, none);
  const RunSummary sum = summarise(run);
  ASSERT_FALSE(sum.y.empty());
  EXPECT_GT(sum.thickness, run.thickness0 + 0.1);  // it did dilate
  EXPECT_LT(sum.y.back(), sum.thickness);
  EXPECT_NEAR(sum.y.back() + sum.y.front(), sum.thickness, 1e-12);
  for (double phi : sum.porosity_profile) EXPECT_LT(phi, 0.6);  // no slab of empty space
}

TEST(ShearRun, EveryGrainIsCheckedForLeaksAndNaN) {
  System s = testing::small_layer();
  EXPECT_EQ(layer_integrity_problem(s), "");
  const std::size_t last = s.grains.free_count - 1;
  System nan_state = s;
  nan_state.grains.vy[last] = std::nan("");
  nan_state.grains.id[last] = 4242;  // as after a spatial sort: the message names the id, not the index
  const std::string nan_why = layer_integrity_problem(nan_state);
  EXPECT_NE(nan_why.find("grain id 4242"), std::string::npos) << nan_why;
  System leaked = s;
  leaked.grains.y[last] = s.bottom_y - 0.3;
  const std::string why = layer_integrity_problem(leaked);
  EXPECT_NE(why.find("left the layer through the bottom wall"), std::string::npos) << why;
}

TEST(ShearRun, ANaNIsReportedWithinTheCheckIntervalNamingTheGrain) {
  // A NaN put into one grain's position mid-run: the run must stop within integrity_check_steps
  // of it (between samples too: samples every 0.05 strain are ~1400 steps apart here), naming a
  // grain by its stable id. Injected one step before a check, the grain named is the one hit.
  DemScene scene = tiny_rbc();
  scene.run.sample_every = 0.05;
  ShearRun run = start_shear(scene, testing::small_layer(), 1);
  RunObserver none;
  ASSERT_GT(run.sample_interval, 2 * integrity_check_steps);
  for (const std::uint64_t lead : {std::uint64_t{60}, integrity_check_steps - 1}) {
    ShearRun copy = run;  // the checks fall at steps 100, 200, ... of run_shear
    advance(copy.system, lead);
    const std::uint64_t injected = copy.system.step;
    copy.system.grains.x[3] = std::nan("");
    const std::uint32_t id = copy.system.grains.id[3];
    try {
      run_shear(copy, none);
      ADD_FAILURE() << "the NaN was not caught";
    } catch (const BlowUp& e) {
      EXPECT_LE(e.step - injected, integrity_check_steps);
      const std::string why = e.what();
      EXPECT_NE(why.find("non-finite position of grain id"), std::string::npos) << why;
      if (lead == integrity_check_steps - 1) {
        EXPECT_NE(why.find("grain id " + std::to_string(id) + " "), std::string::npos) << why;
      }
    }
  }
}

TEST(Scene, WallSpacingRangeCannotLeakAndDefaultsSuitThinLayers) {
  DemScene scene = tiny_rbc();  // H = 10: the fixed default exclusion of 6 d would be refused
  EXPECT_NO_THROW(validate(scene));
  resolve_defaults(scene);
  EXPECT_DOUBLE_EQ(scene.run.wall_exclusion, 2.5);
  EXPECT_DOUBLE_EQ(leak_free_wall_spacing(scene.sample.sizes), 1.52);
  scene.sample.walls.spacing = 1.5;
  EXPECT_NO_THROW(validate(scene));
  scene.sample.walls.spacing = 1.6;  // two 0.8 d wall grains leave a gap of 0.8 d: a leak
  try {
    validate(scene);
    FAIL() << "spacing 1.6 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walls.spacing"), std::string::npos) << e.what();
  }
}

TEST(Preparation, ReachesTheDenseStateAtSeveralShapes) {
  // Square, wide-and-thin and tall-and-narrow layers: the prepared porosity lies in the band
  // the preparation guarantees (it refuses otherwise), and near the thickness asked for.
  for (const auto& [length, thickness] : {std::pair{24.0, 16.0}, std::pair{40.0, 8.0}, std::pair{12.0, 40.0}}) {
    const System& s = testing::small_layer(length, thickness, 11);
    const PreparationOptions band;
    EXPECT_TRUE(band.accepts(length, thickness, prepared_porosity(s)))
        << length << " x " << thickness << ": " << prepared_porosity(s);
    EXPECT_NEAR(s.thickness(), thickness, 0.1 * thickness) << length << " x " << thickness;
  }
}

TEST(Preparation, RefusesASampleOutsideTheDenseBand) {
  SampleSpec spec;
  spec.layer = {12.0, 10.0};
  spec.seed = 7;
  PreparationOptions options;
  options.dense_porosity = 0.30;  // a band no dense packing reaches
  options.porosity_tolerance = 0.01;
  try {
    prepare_sample(spec, options);
    FAIL() << "a sample outside the band was handed out";
  } catch (const PreparationFailed& e) {
    EXPECT_NE(std::string(e.what()).find("outside the dense-state band"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gouge::dem
