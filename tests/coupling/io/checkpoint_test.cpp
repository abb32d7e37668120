// Checkpoints: a resumed run repeats an unbroken one bit for bit; damaged files are refused.
#include "coupling/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>
#include <vector>

#include "coupling/io/hdf5_io.hpp"
#include "coupling/runs/dem_result.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/run_summary.hpp"
#include "dem/test_systems.hpp"
#include "temp_dir.hpp"

namespace gouge {
namespace {

dem::DemScene tiny_scene() {
  dem::DemScene scene;
  scene.sample.layer = {12.0, 10.0};
  scene.sample.seed = 3;
  scene.loading.normal_stress = 1e-4;
  scene.loading.inertial_number = 5e-2;
  scene.run.strain = 0.6;
  scene.run.checkpoint_every = 0.2;
  return scene;
}

struct StopAfterFirstCheckpoint : dem::RunObserver {
  std::string path;
  bool saved = false;
  void checkpoint(const dem::ShearRun& run) override {
    io::save_checkpoint(path, run, "scene");
    saved = true;
  }
  bool keep_going(const dem::ShearRun&) override { return !saved; }
};

std::string temp_path(const std::string& name) { return testing::temp_file(name); }

TEST(Checkpoint, ResumedRunIsBitwiseIdenticalToUnbrokenRun) {
  const dem::DemScene scene = tiny_scene();
  const dem::System sample = dem::prepare_sample(scene.sample);
  dem::ShearRun unbroken = dem::start_shear(scene, sample, 1);
  dem::RunObserver none;
  dem::run_shear(unbroken, none);

  dem::ShearRun first = dem::start_shear(scene, sample, 1);
  StopAfterFirstCheckpoint stopper;
  stopper.path = temp_path("resume.ckpt");
  dem::run_shear(first, stopper);
  ASSERT_TRUE(stopper.saved);
  ASSERT_LT(first.strain(), scene.run.strain);
  std::string toml;
  dem::ShearRun resumed = io::load_checkpoint(stopper.path, toml, 1);
  EXPECT_EQ(toml, "scene");
  resumed.scene = scene;
  dem::run_shear(resumed, none);

  EXPECT_EQ(resumed.system.step, unbroken.system.step);
  EXPECT_EQ(resumed.system.grains.x, unbroken.system.grains.x);
  EXPECT_EQ(resumed.system.grains.vx, unbroken.system.grains.vx);
  EXPECT_EQ(resumed.system.list.spring, unbroken.system.list.spring);
  ASSERT_EQ(resumed.series.size(), unbroken.series.size());
  for (std::size_t k = 0; k < unbroken.series.size(); ++k)
    EXPECT_EQ(resumed.series[k].friction_boundary, unbroken.series[k].friction_boundary);
  EXPECT_EQ(dem::summarise(resumed).friction.value, dem::summarise(unbroken).friction.value);
  std::filesystem::remove(stopper.path);
}

TEST(Checkpoint, DamagedOrForeignFilesAreRefused) {
  const dem::DemScene scene = tiny_scene();
  dem::ShearRun run = dem::start_shear(scene, dem::prepare_sample(scene.sample), 1);
  const std::string path = temp_path("damaged.ckpt");
  io::save_checkpoint(path, run, "scene");
  std::string toml;
  EXPECT_NO_THROW(io::load_checkpoint(path, toml, 1));
  // Flip one byte in the payload: checksum mismatch.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  EXPECT_THROW(io::load_checkpoint(path, toml, 1), std::runtime_error);
  // Truncated.
  std::filesystem::resize_file(path, 50);
  EXPECT_THROW(io::load_checkpoint(path, toml, 1), std::runtime_error);
  // Foreign.
  { std::ofstream(path) << "not a checkpoint"; }
  EXPECT_THROW(io::load_checkpoint(path, toml, 1), std::runtime_error);
  EXPECT_THROW(io::load_sample(path), std::runtime_error);
  std::filesystem::remove(path);
}

/// Rewrites the version field of a framed file (bytes 8-11, outside the payload's checksum).
void set_version(const std::string& path, std::uint32_t version) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(8);
  f.write(reinterpret_cast<const char*>(&version), sizeof version);
}

TEST(Checkpoint, AnOlderVersionResumesOnlyWhereItsEngineComputesAsThisOne) {
  const dem::DemScene scene = tiny_scene();
  dem::ShearRun run = dem::start_shear(scene, dem::prepare_sample(scene.sample), 1);
  const std::string path = temp_path("older.ckpt");
  io::save_checkpoint(path, run, "scene");
  std::string toml;
  for (int threads : {0, 1, 2}) EXPECT_NO_THROW(io::load_checkpoint(path, toml, threads));
  // The one-thread engine of one_thread_checkpoint_version is this one; more threads are not.
  set_version(path, io::one_thread_checkpoint_version);
  EXPECT_NO_THROW(io::load_checkpoint(path, toml, 1));
  for (int threads : {0, 2}) {
    try {
      io::load_checkpoint(path, toml, threads);
      ADD_FAILURE() << "an older checkpoint resumed on " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--threads 1"), std::string::npos) << e.what();
    }
  }
  set_version(path, io::one_thread_checkpoint_version - 1);
  EXPECT_THROW(io::load_checkpoint(path, toml, 1), std::runtime_error);
  set_version(path, io::checkpoint_version + 1);
  EXPECT_THROW(io::load_checkpoint(path, toml, 1), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(ResultFile, HoldsTheContractLayout) {
  dem::DemScene scene = tiny_scene();
  scene.run.strain = 0.2;
  dem::ShearRun run = dem::start_shear(scene, dem::prepare_sample(scene.sample), 1);
  dem::RunObserver none;
  dem::run_shear(run, none);
  const std::string path = temp_path("result.h5");
  io::write_dem_result(path, "toml text", run, dem::summarise(run));
  io::H5Handle file = io::open_file(path);
  for (const char* name : {"/scene",
                           "/summary",
                           "/profiles/y",
                           "/profiles/velocity_x",
                           "/profiles/shear_rate",
                           "/profiles/porosity",
                           "/profiles/stress_xy",
                           "/profiles/stress_yy",
                           "/profiles/velocity_x_err",
                           "/profiles/porosity_err",
                           "/series/time",
                           "/series/strain",
                           "/series/top_velocity_x",
                           "/series/thickness",
                           "/series/friction_boundary",
                           "/series/porosity",
                           "/series/com_velocity_x",
                           "/snapshots/velocity_x",
                           "/snapshots/porosity",
                           "/snapshots/time"})
    EXPECT_TRUE(io::has_object(file, name)) << name;
  io::H5Handle summary = io::open_group(file, "summary");
  for (const char* attr : {"inertial_number", "friction", "porosity", "normal_stress", "wall_velocity", "thickness",
                           "friction_err", "porosity_err", "shear_stress_fluctuation", "slip_bottom", "slip_top",
                           "bulk_shear_rate", "grains", "steps", "cpu_seconds", "wall_seconds", "threads"})
    EXPECT_TRUE(io::has_attribute(summary, attr)) << attr;
  EXPECT_EQ(io::read_string_attribute(summary, "state"), "transient");
  io::H5Handle scene_group = io::open_group(file, "scene");
  EXPECT_EQ(io::read_string_attribute(scene_group, "toml"), "toml text");
  EXPECT_EQ(io::read_dataset(file, "/series/time").size(), run.series.size());
  // The values, not only the names: each read back equal to what the run holds (the writer
  // stores doubles; nothing may be reordered, truncated or recomputed on the way).
  const dem::RunSummary s = dem::summarise(run);
  EXPECT_EQ(io::read_double_attribute(summary, "friction"), s.friction.value);
  EXPECT_EQ(io::read_double_attribute(summary, "friction_err"), s.friction.error);
  EXPECT_EQ(io::read_double_attribute(summary, "friction_samples"), s.friction.samples);
  EXPECT_EQ(io::read_double_attribute(summary, "porosity"), s.porosity.value);
  EXPECT_EQ(io::read_double_attribute(summary, "inertial_number"), s.inertial_number.value);
  EXPECT_EQ(io::read_double_attribute(summary, "wall_velocity"), s.wall_velocity);
  EXPECT_EQ(io::read_double_attribute(summary, "thickness"), s.thickness);
  EXPECT_EQ(io::read_double_attribute(summary, "normal_stress"), scene.loading.normal_stress);
  EXPECT_EQ(io::read_double_attribute(summary, "grains"), static_cast<double>(run.system.grains.free_count));
  EXPECT_EQ(io::read_double_attribute(summary, "steps"), static_cast<double>(run.system.step));
  EXPECT_EQ(io::read_dataset(file, "/profiles/y"), s.y);
  EXPECT_EQ(io::read_dataset(file, "/profiles/velocity_x"), s.velocity_x);
  EXPECT_EQ(io::read_dataset(file, "/profiles/porosity"), s.porosity_profile);
  EXPECT_EQ(io::read_dataset(file, "/profiles/stress_xy"), s.stress_xy);
  const std::vector<double> time = io::read_dataset(file, "/series/time"),
                            friction = io::read_dataset(file, "/series/friction_boundary");
  ASSERT_EQ(time.size(), run.series.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    EXPECT_EQ(time[k], run.series[k].time) << k;
    EXPECT_EQ(friction[k], run.series[k].friction_boundary) << k;
  }
  const auto frames = io::read_dataset_2d(file, "/snapshots/velocity_x");
  ASSERT_EQ(frames.size(), run.snapshots.velocity_x.size());
  for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k], run.snapshots.velocity_x[k]) << k;
  std::filesystem::remove(path);
  EXPECT_THROW(io::open_file(path), std::invalid_argument);
}

TEST(SampleCache, ADifferentSeedSizeWallOrLawNeverSharesAFile) {
  // The cache file is named by a hash of every input of the preparation: changing any one of
  // them (seed, size, wall, contact law, preparation) must give another file; the same spec
  // the same file.
  const dem::SampleSpec base = tiny_scene().sample;
  const std::string dir = testing::temp_file("cache");
  const std::string base_path = io::sample_cache_path(base, dir);
  EXPECT_EQ(io::sample_cache_path(base, dir), base_path);
  std::vector<std::pair<const char*, dem::SampleSpec>> variants;
  auto vary = [&](const char* what, auto change) {
    dem::SampleSpec s = base;
    change(s);
    variants.emplace_back(what, s);
  };
  vary("seed", [](dem::SampleSpec& s) { s.seed += 1; });
  vary("length", [](dem::SampleSpec& s) { s.layer.length += 1; });
  vary("thickness", [](dem::SampleSpec& s) { s.layer.thickness += 1; });
  vary("walls.spacing", [](dem::SampleSpec& s) { s.walls.spacing += 0.1; });
  vary("walls.touching", [](dem::SampleSpec& s) { s.walls.touching = !s.walls.touching; });
  vary("kn", [](dem::SampleSpec& s) { s.law.kn *= 2; });
  vary("kt", [](dem::SampleSpec& s) { s.law.kt *= 2; });
  vary("gamma_n", [](dem::SampleSpec& s) { s.law.gamma_n *= 2; });
  vary("mu_g", [](dem::SampleSpec& s) { s.law.mu_g *= 2; });
  vary("size_spread", [](dem::SampleSpec& s) { s.sizes.spread *= 0.5; });
  vary("size_width", [](dem::SampleSpec& s) { s.sizes.width *= 0.5; });
  vary("preparation_stress", [](dem::SampleSpec& s) { s.preparation_stress *= 2; });
  vary("preshear_strain", [](dem::SampleSpec& s) { s.preshear_strain += 1; });
  vary("preshear_slow_inertial_number", [](dem::SampleSpec& s) { s.preshear_slow_inertial_number *= 2; });
  vary("preshear_slow_strain", [](dem::SampleSpec& s) { s.preshear_slow_strain += 0.1; });
  std::set<std::string> seen{base_path};
  for (const auto& [what, spec] : variants) {
    const std::string path = io::sample_cache_path(spec, dir);
    EXPECT_NE(path, base_path) << what;
    EXPECT_TRUE(seen.insert(path).second) << what << " collides with another variant";
  }
}

}  // namespace
}  // namespace gouge

namespace gouge {
namespace {

TEST(Checkpoint, ResumeOnAnotherThreadCountKeepsEverySpring) {
  // A 2-thread run checkpointed, resumed on 1 thread: the list and every spring are as stored,
  // and one step later each spring equals the unbroken 2-thread run's to rounding (the force
  // sums are ordered differently; 1e-12 of a spring of ~1e-3).
  const dem::DemScene scene = tiny_scene();
  dem::ShearRun run = dem::start_shear(scene, dem::prepare_sample(scene.sample), 2);
  StopAfterFirstCheckpoint stopper;
  stopper.path = temp_path("threads.ckpt");
  dem::run_shear(run, stopper);
  std::string toml;
  dem::ShearRun resumed = io::load_checkpoint(stopper.path, toml, 1);
  const auto stored = dem::testing::springs_of(resumed.system);
  ASSERT_GT(stored.size(), 10u);
  EXPECT_EQ(stored, dem::testing::springs_of(run.system));
  dem::use_threads(resumed.system, 1);
  EXPECT_EQ(dem::testing::springs_of(resumed.system), stored);
  dem::step(resumed.system);
  dem::step(run.system);
  const auto a = dem::testing::springs_of(resumed.system), b = dem::testing::springs_of(run.system);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(std::get<0>(a[k]), std::get<0>(b[k]));
    EXPECT_EQ(std::get<1>(a[k]), std::get<1>(b[k]));
    EXPECT_NEAR(std::get<2>(a[k]), std::get<2>(b[k]), 1e-12);
  }
  std::filesystem::remove(stopper.path);
}

}  // namespace
}  // namespace gouge
