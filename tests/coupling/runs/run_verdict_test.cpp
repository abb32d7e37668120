// The verdict as stored: the band analysis on the kept frames only, with the scene's wall
// exclusion; a stored run judged again; the momentum-balance check on real runs.
#include "coupling/runs/run_verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "coupling/cli/fit_command.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/runs/dem_result.hpp"
#include "dem/preparation.hpp"
#include "temp_dir.hpp"

namespace gouge {
namespace {

constexpr double H = 48, V = 1.0;

std::vector<double> slab_centres() {
  std::vector<double> y;
  for (int k = 0; k < 24; ++k) y.push_back(2.0 * k + 1.0);
  return y;
}

/// A band at `centre` (a tanh step of width 1.5 d: faster than V/H within ~5 d) with the
/// porosity 0.200 inside and 0.185 outside.
void banded_frame(double centre, std::vector<double>& v, std::vector<double>& p, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  v.clear(), p.clear();
  for (double yk : slab_centres()) {
    v.push_back(V / (1 + std::exp(-(yk - centre) / 1.5)) + noise(rng));
    p.push_back(std::abs(yk - centre) < 5.0 ? 0.200 : 0.185);  // where the rate exceeds V/H
  }
}

TEST(BandAnalysis, FramesBeforeTheCutNeverReachIt) {
  // 20 frames at t = 0..19: banded before t = 10 (the start-up), uniform shear after. Cut at
  // t = 10, the analysis sees 10 frames and no band; all 20 frames would give half banded.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  dem::ShearRun run;
  run.scene.run.wall_exclusion = 6.0;
  for (int f = 0; f < 20; ++f) {
    std::vector<double> v, p;
    if (f < 10) {
      banded_frame(24.0, v, p, rng);
    } else {
      for (double yk : slab_centres()) v.push_back(V * yk / H + noise(rng)), p.push_back(0.19);
    }
    run.snapshots.time.push_back(f);
    run.snapshots.velocity_x.push_back(v);
    run.snapshots.porosity.push_back(p);
  }
  dem::RunSummary s;
  s.y = slab_centres();
  s.wall_velocity = V;
  s.thickness = H;
  s.transient_time = 10.0;
  s.flowing_end_time = 19.0;
  const LocalizationReport kept = io::run_localization(run, s);
  EXPECT_EQ(kept.frames, 10u);
  EXPECT_EQ(kept.banded_fraction, 0.0);
  s.transient_time = 0.0;
  EXPECT_NEAR(io::run_localization(run, s).banded_fraction, 0.5, 0.05);  // the test can fail
  // A stopped run's tail (after flowing_end_time) is left out too.
  s.transient_time = 10.0;
  s.flowing_end_time = 14.5;
  EXPECT_EQ(io::run_localization(run, s).frames, 5u);
}

TEST(BandAnalysis, PorosityContrastIsMeasuredOutsideTheScenesWallExclusion) {
  // Banded frames with porosity 0.200 in the band and 0.185 elsewhere, plus loose, fast slabs
  // at both walls (porosity 0.30 within 5 d, velocity jumps there: wall slip zones). Excluding
  // 6 d the contrast is the band's: inside 0.200, outside 0.185 (noise of 0.01 V moves the
  // band's edge slabs across the V/H line now and then: 0.003 and 0.001). Excluding 1 d the
  // wall slabs count as fast and loose and push inside up by > 0.01.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> where(16, 32);
  std::vector<std::vector<double>> velocity, porosity;
  const std::vector<double> y = slab_centres();
  for (int f = 0; f < 40; ++f) {
    std::vector<double> v, p;
    banded_frame(where(rng), v, p, rng);
    v.front() -= 0.3, v.back() += 0.3;  // slip: fast slabs by the walls
    for (std::size_t k = 0; k < y.size(); ++k)
      if (y[k] < 5 || y[k] > H - 5) p[k] = 0.30;
    velocity.push_back(v);
    porosity.push_back(p);
  }
  const LocalizationReport inner = analyse_localization(velocity, porosity, y, V, H, 6.0);
  EXPECT_NEAR(inner.porosity_inside, 0.200, 0.003);
  EXPECT_NEAR(inner.porosity_outside, 0.185, 0.001);
  const LocalizationReport all = analyse_localization(velocity, porosity, y, V, H, 1.0);
  EXPECT_GT(all.porosity_inside - inner.porosity_inside, 0.01);
}

dem::DemScene small_rbc(double strain) {
  dem::DemScene scene;
  scene.sample.layer = {24.0, 24.0};
  scene.sample.seed = 5;
  scene.loading.normal_stress = 1e-4;
  scene.loading.inertial_number = 0.15;
  scene.run.strain = strain;
  return scene;
}

/// The 24 x 24 sample of small_rbc, prepared once for the tests below.
const dem::System& small_sample() {
  static const dem::System sample = dem::prepare_sample(small_rbc(1).sample);
  return sample;
}

TEST(RunVerdict, MomentumBalanceHoldsInASteadyRunAndIsNotCheckedInATransientOne) {
  // L = H = 24, I = 0.15: after 12 strains the stress-tensor friction (interior slabs) equals
  // the boundary friction within 3% or 2 combined standard errors (measured 0.411 against
  // 0.426); at 3 strains the same layer is still dilating (transient) and nothing is claimed.
  // 12 strains hold 12 independent porosity samples, fewer than a reference run's 20: this
  // test of the momentum balance asks for 10 (the verdict's own thresholds are tested in
  // tests/dem/steady_state_test.cpp).
  const dem::System& sample = small_sample();
  dem::RunObserver none;
  dem::DemScene scene = small_rbc(12);
  scene.run.steady_min_samples = 10;
  dem::ShearRun long_run = dem::start_shear(scene, sample, 1);
  dem::run_shear(long_run, none);
  const dem::RunSummary steady = dem::summarise(long_run);
  EXPECT_EQ(std::string(dem::to_string(steady.state)), "steady") << steady.reason;
  EXPECT_EQ(steady.momentum_balance, "ok") << steady.friction_stress.value << " vs " << steady.friction_boundary.value;
  dem::ShearRun short_run = dem::start_shear(small_rbc(3), sample, 1);
  dem::run_shear(short_run, none);
  const dem::RunSummary early = dem::summarise(short_run);
  EXPECT_EQ(std::string(dem::to_string(early.state)), "transient");
  EXPECT_EQ(early.momentum_balance, "not_checked");
  // The rule itself: 3%, or 2 combined standard errors.
  EXPECT_EQ(dem::momentum_balance({0.412, 0.001, 20}, {0.400, 0.001, 20}), "ok");        // 3.0%
  EXPECT_EQ(dem::momentum_balance({0.430, 0.011, 20}, {0.400, 0.011, 20}), "ok");        // 7.5%, 1.9 SE
  EXPECT_EQ(dem::momentum_balance({0.430, 0.005, 20}, {0.400, 0.005, 20}), "violated");  // 7.5%, 4.2 SE

  // The stored run judged again from its /series: the same verdict and numbers, bit for bit,
  // and the band analysis of the kept frames only.
  const std::string path = testing::temp_file("verdict_run.h5");
  io::write_dem_result(path, "[run]\nstrain = 12\n", long_run, steady);
  io::H5Handle written = io::open_file(path);
  io::H5Handle summary = io::open_group(written, "summary");
  std::size_t kept_frames = 0;
  for (double t : long_run.snapshots.time) kept_frames += t >= steady.transient_time && t <= steady.flowing_end_time;
  EXPECT_EQ(io::read_double_attribute(summary, "band_frames"), static_cast<double>(kept_frames));
  EXPECT_LT(kept_frames, long_run.snapshots.time.size());
  EXPECT_GT(io::read_double_attribute(summary, "independent_samples_porosity"), 10.0);
  std::filesystem::remove(path);
}

TEST(RunVerdict, AStoredRunJudgedAgainKeepsItsNumbersAndRelabelsAnOldVerdict) {
  const dem::DemScene scene = small_rbc(4);
  dem::ShearRun run = dem::start_shear(scene, small_sample(), 1);
  dem::RunObserver none;
  dem::run_shear(run, none);
  const dem::RunSummary s = dem::summarise(run);
  const std::string path = testing::temp_file("rejudge_run.h5");
  io::write_dem_result(path,
                       "[layer]\nlength = 24\nthickness = 24\n[loading]\nnormal_stress = 1e-4\ninertial_number = "
                       "0.15\n[run]\nstrain = 4\nseed = 5\n",
                       run, s);
  {  // As an older rule would have left it: steady, no reason.
    io::H5Handle file = io::open_file_for_update(path);
    io::H5Handle g = io::open_group(file, "summary");
    io::write_attribute(g, "state", std::string("steady"));
    io::write_attribute(g, "state_reason", std::string(""));
  }
  const io::Rejudged r = io::rejudge_result(path);
  EXPECT_EQ(r.old_state, "steady");
  EXPECT_EQ(r.new_state, dem::to_string(s.state));
  EXPECT_EQ(r.reason, s.reason);
  io::H5Handle file = io::open_file(path);
  io::H5Handle g = io::open_group(file, "summary");
  EXPECT_EQ(io::read_string_attribute(g, "state"), dem::to_string(s.state));
  EXPECT_EQ(io::read_double_attribute(g, "porosity"), s.porosity.value);
  EXPECT_EQ(io::read_double_attribute(g, "porosity_err"), s.porosity.error);
  EXPECT_EQ(io::read_double_attribute(g, "friction_samples"), s.friction.samples);
  EXPECT_EQ(io::read_double_attribute(g, "profiles_transient_strain"), s.transient_strain);
  std::filesystem::remove(path);
}

TEST(RunVerdict, GougeFitTakesATransientRunOnlyWhenAskedAndCountsIt) {
  // One stored run three times over: as written (transient, 3 strains), relabelled steady, and
  // relabelled stopped. The fit's inputs: the steady one; with --include-transient also the
  // transient one, counted; the stopped one never.
  dem::ShearRun run = dem::start_shear(small_rbc(3), small_sample(), 1);
  dem::RunObserver none;
  dem::run_shear(run, none);
  const dem::RunSummary s = dem::summarise(run);
  ASSERT_EQ(std::string(dem::to_string(s.state)), "transient");
  const std::vector<std::string> states = {"transient", "steady", "stopped"};
  std::vector<std::string> paths;
  for (const auto& state : states) {
    paths.push_back(testing::temp_file("fit_input_" + state + ".h5"));
    io::write_dem_result(paths.back(), "[run]\nstrain = 3\n", run, s);
    io::H5Handle file = io::open_file_for_update(paths.back());
    io::H5Handle g = io::open_group(file, "summary");
    io::write_attribute(g, "state", state);
  }
  std::size_t skipped = 0, taken = 0;
  const std::vector<ResultFile> steady_only = read_steady_dem_runs(paths, skipped);
  ASSERT_EQ(steady_only.size(), 1u);
  EXPECT_EQ(steady_only[0].state, "steady");
  EXPECT_EQ(skipped, 2u);
  skipped = 0;
  const std::vector<ResultFile> with_transient = read_steady_dem_runs(paths, skipped, true, &taken);
  ASSERT_EQ(with_transient.size(), 2u);
  EXPECT_EQ(with_transient[0].state, "transient");
  EXPECT_EQ(with_transient[1].state, "steady");
  EXPECT_EQ(skipped, 1u);
  EXPECT_EQ(taken, 1u);
  for (const auto& p : paths) std::filesystem::remove(p);
}

}  // namespace
}  // namespace gouge
