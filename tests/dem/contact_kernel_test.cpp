// The contact kernels (dem/contact_kernel.hpp) compute bitwise the same trajectory: the vector
// kernel is a faster way to the scalar loop's numbers, not an approximation of them. Compared
// with == (not a tolerance): any difference means an operation differs, and a checkpoint
// written with one kernel would no longer resume bit for bit with the other.
#include "dem/contact_kernel.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "dem/integrator.hpp"
#include "dem/shear_run.hpp"
#include "test_systems.hpp"

namespace gouge::dem {
namespace {

using testing::Disk;
using testing::free_disks;

/// The number of positions where two arrays differ (bitwise; NaN never expected).
std::size_t differences(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return a.size() + b.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += !(a[i] == b[i]);
  return n;
}

std::size_t state_differences(const System& a, const System& b) {
  std::size_t n = 0;
  const Grains &g = a.grains, &h = b.grains;
  n += differences(g.x, h.x) + differences(g.y, h.y) + differences(g.vx, h.vx) + differences(g.vy, h.vy);
  n += differences(g.omega, h.omega) + differences(g.fx, h.fx) + differences(g.fy, h.fy);
  n += differences(g.torque, h.torque) + differences(a.list.spring, b.list.spring);
  n += !(a.top.y == b.top.y) + !(a.top.vx == b.top.vx) + !(a.top.vy == b.top.vy);
  return n;
}

/// Steps `steps` times on each kernel in turn from the same state, comparing every 100 steps.
void expect_same_trajectory(System scalar, int threads, std::uint64_t steps) {
  System vector = scalar;
  scalar.workspace.kernel = ContactKernel::scalar;
  vector.workspace.kernel = ContactKernel::avx512;
  scalar.threads = vector.threads = threads;
  balance_rows(scalar.list, threads);
  balance_rows(vector.list, threads);
  for (std::uint64_t done = 0; done < steps; done += 100) {
    advance(scalar, 100);
    advance(vector, 100);
    ASSERT_EQ(state_differences(scalar, vector), 0u) << "after " << done + 100 << " steps on " << threads << " threads";
    ASSERT_EQ(scalar.last_contacts.contacts, vector.last_contacts.contacts);
    ASSERT_EQ(scalar.last_contacts.max_overlap, vector.last_contacts.max_overlap);
  }
  EXPECT_GT(scalar.list.builds, 2u) << "the comparison should cross neighbour-list rebuilds";
}

ShearRun sheared_layer(LoadingMode mode) {
  DemScene scene;
  scene.sample.layer = {12.0, 10.0};
  scene.sample.seed = 7;
  scene.loading.mode = mode;
  scene.loading.normal_stress = 1e-3;
  scene.loading.inertial_number = 0.1;
  scene.loading.stress_ratio = 0.4;
  return start_shear(scene, testing::small_layer(), 1);
}

TEST(ContactKernel, SameShearTrajectoryOnOneAndTwoThreads) {
  if (!avx512_available()) GTEST_SKIP() << "this CPU has no AVX-512: only the scalar kernel runs here";
  const ShearRun rate = sheared_layer(LoadingMode::rate);
  expect_same_trajectory(rate.system, 1, 1000);
  expect_same_trajectory(rate.system, 2, 1000);
  expect_same_trajectory(sheared_layer(LoadingMode::stress).system, 1, 1000);
}

TEST(ContactKernel, SameForcesForEveryBranchOfTheLaw) {
  if (!avx512_available()) GTEST_SKIP() << "this CPU has no AVX-512: only the scalar kernel runs here";
  // A dense gas of polydisperse disks with fast random motion: contacts form, slide, stick and
  // break, and a list length that is no multiple of 8 exercises the vector tail.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Disk> disks;
  for (int row = 0; row < 9; ++row)
    for (int col = 0; col < 13; ++col)
      disks.push_back({col * 0.92 + 0.1 * u(rng), row * 0.92 + 0.1 * u(rng), 0.8 + 0.4 * u(rng), 0.05 * (u(rng) - 0.5),
                       0.05 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5)});
  for (const bool attraction : {false, true})
    for (const double gamma_t : {0.0, 0.3})
      for (const double kt : {0.5, 0.0}) {
        LinearSpringDashpot law;
        law.allow_attraction = attraction;
        law.gamma_t = gamma_t;
        law.kt = kt;
        SCOPED_TRACE(::testing::Message() << "attraction " << attraction << " gamma_t " << gamma_t << " kt " << kt);
        expect_same_trajectory(free_disks(disks, 13 * 0.92, law, 0.05), 1, 600);
      }
}

TEST(ContactKernel, NamesAndRefusals) {
  EXPECT_EQ(parse_kernel("scalar"), ContactKernel::scalar);
  EXPECT_EQ(parse_kernel("avx512"), ContactKernel::avx512);
  EXPECT_EQ(parse_kernel("auto"), ContactKernel::automatic);
  EXPECT_THROW(parse_kernel("sse"), std::invalid_argument);
  EXPECT_EQ(resolve_kernel(ContactKernel::scalar), ContactKernel::scalar);
  EXPECT_NE(resolve_kernel(ContactKernel::automatic), ContactKernel::automatic);
  if (!avx512_available()) {
    EXPECT_THROW(resolve_kernel(ContactKernel::avx512), std::invalid_argument);
  }
}

}  // namespace
}  // namespace gouge::dem
