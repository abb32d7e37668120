// A checkpoint is resumed bit for bit only by an engine that computes exactly as the one that
// wrote it. This test pins the shear engine: a prepared sample (itself pinned by
// preparation_version_test) is sheared for 1500 steps on one and on two threads, and the
// state's checksum must equal the one recorded when io::checkpoint_version was last raised.
// When it fails after a change to the engine, the change computes differently: raise
// checkpoint_version (coupling/io/checkpoint.hpp) and record the new checksums here.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "checksum.hpp"
#include "coupling/io/checkpoint.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/shear_run.hpp"

namespace gouge::dem {
namespace {

/// FNV-1a over the bytes of every grain's state, every listed spring and the top wall.
std::uint64_t state_checksum(const System& s) {
  gouge::testing::Checksum h;
  const Grains& g = s.grains;
  for (const std::vector<double>* a : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque}) h.add_all(*a);
  h.add_all(s.list.spring);
  for (double v : {s.top.y, s.top.vx, s.top.vy, s.top.displacement_x, s.time}) h.add(v);
  return h.value();
}

std::uint64_t sheared_checksum(const SampleSpec& spec, const System& prepared, int threads) {
  DemScene scene;
  scene.sample = spec;
  scene.loading.mode = LoadingMode::rate;
  scene.loading.normal_stress = 1e-3;
  scene.loading.inertial_number = 0.05;
  ShearRun run = start_shear(scene, prepared, threads);
  advance(run.system, 1500);
  return state_checksum(run.system);
}

// Recorded with checkpoint_version 8 (the engine of preparation_version 3). The one-thread
// checksum is version 6's (io::one_thread_checkpoint_version): only a team's split changed
// in 7 and 8.
constexpr std::uint32_t recorded_version = 8;
constexpr std::uint64_t recorded_one_thread = 0xe0c0a929c517b51aULL;
constexpr std::uint64_t recorded_two_threads = 0x85f9d1ef18bd99d2ULL;

TEST(EngineVersion, AShearedStateChangesOnlyWithTheCheckpointVersion) {
  SampleSpec spec;
  spec.layer = {12.0, 10.0};
  spec.seed = 3;
  const System prepared = prepare_sample(spec);
  const std::uint64_t one = sheared_checksum(spec, prepared, 1), two = sheared_checksum(spec, prepared, 2);
  EXPECT_EQ(io::checkpoint_version, recorded_version)
      << "record this engine's checksums: " << std::hex << one << " " << two;
  EXPECT_EQ(one, recorded_one_thread) << "one thread: the engine computes differently from the one that wrote "
                                         "version-6 to 8 checkpoints: raise checkpoint_version and "
                                         "one_thread_checkpoint_version, and record "
                                      << std::hex << one;
  EXPECT_EQ(two, recorded_two_threads) << "two threads: raise checkpoint_version and record " << std::hex << two;
}

}  // namespace
}  // namespace gouge::dem
