// Velocity Verlet with contacts: energy, momentum, periodic wrapping, neighbour lists.
#include "dem/integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <tuple>

#include "dem/neighbour_list.hpp"
#include "dem/spatial_sort.hpp"
#include "test_systems.hpp"

namespace gouge::dem {
namespace {

using testing::Disk;
using testing::free_disks;

/// Closed elastic system: layer between a fixed bottom wall and a free top wall under a
/// constant load N (its potential N L y_top belongs to the energy).
double total_energy(const System& s) {
  return kinetic_energy(s) + elastic_energy(s) + s.loading.normal_stress * s.box.length * s.top.y;
}

/// A small layer made frictionless and elastic, settled to equilibrium under N = 1e-4. Walls
/// of spacing 1.0 (no gaps): with gapped walls a grain can rattle in a gap, its contact
/// opening and closing, and each such event adds an error of its own (see below).
const System& elastic_layer() {
  static const System settled = [] {
    SampleSpec spec;
    spec.layer = {12.0, 10.0};
    spec.seed = 7;
    spec.walls.spacing = 1.0;
    System s = prepare_sample(spec);
    s.law.gamma_t = s.law.mu_g = 0.0;
    std::fill(s.list.spring.begin(), s.list.spring.end(), 0.0);
    s.loading.mode = LoadingMode::stress;
    initialise_forces(s);
    settle(s, 1e-4, 0.05, 400000);
    s.law.gamma_n = 0.0;
    return s;
  }();
  return settled;
}

double max_energy_error(double dt, double duration, std::uint64_t seed) {
  System s = elastic_layer();
  s.dt = dt;
  s.loading.mode = LoadingMode::stress;
  s.loading.shear_stress = 0.0;
  s.loading.normal_stress = 1e-4;  // the preparation stress: the packing is in equilibrium
  // The settled packing vibrating with velocities ~1e-5 (overlaps are ~1e-4 d): contacts
  // persist, so the dynamics is smooth and Verlet's error is its textbook O(dt^2). (Where
  // contacts open and close, each event adds an error whose size depends on the phase of the
  // step at contact exit; the max over a chaotic many-body run then scales erratically.)
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> v(0.0, 1e-5);
  for (std::size_t i = 0; i < s.grains.free_count; ++i) {
    s.grains.vx[i] = v(rng);
    s.grains.vy[i] = v(rng);
    s.grains.omega[i] = v(rng);
  }
  initialise_forces(s);
  const double e0 = total_energy(s), scale = kinetic_energy(s);
  double worst = 0.0;
  const auto steps = static_cast<std::uint64_t>(std::llround(duration / dt));
  for (std::uint64_t k = 0; k < steps; ++k) {
    step(s);
    if (k % 50 == 0) worst = std::max(worst, std::abs(total_energy(s) - e0) / scale);
  }
  return worst;
}

TEST(Integrator, EnergyConservedWithoutDissipationAndErrorScalesAsDtSquared) {
  // Duration 2000 t0: 1e5 steps at dt = 0.02. Errors summed over three initial conditions.
  const double dts[3] = {0.04, 0.02, 0.01};
  double error[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (std::uint64_t seed : {1, 2, 3}) error[k] += max_energy_error(dts[k], 2000.0, seed) / 3.0;
  std::printf("max relative energy error: dt=0.04 %.3e, 0.02 %.3e, 0.01 %.3e\n", error[0], error[1], error[2]);
  // Errors are relative to the vibrational (initial kinetic) energy. Stated bound over 1e5
  // steps at dt = 0.02: (omega dt)^2 / 4 = 3e-4 for the stiffest mode, omega = sqrt(kn / m_eff)
  // = 1.77 for two of the smallest grains (Verlet's energy oscillates with amplitude ~ (omega dt)^2/8).
  EXPECT_LT(error[1], 3e-4);
  // Order of convergence from the three steps: 2 within +-0.5.
  const double order = std::log(error[0] / error[2]) / std::log(4.0);
  EXPECT_NEAR(order, 2.0, 0.5);
}

TEST(Integrator, LinearMomentumConservedInPeriodicBox) {
  // Inelastic frictional collisions among free disks, many across the periodic boundary.
  std::vector<Disk> disks;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 8; ++col)
      disks.push_back({col * 1.25 + 0.3 * (row % 2), row * 1.25, 1.0 + 2 * u(rng), u(rng), u(rng), u(rng)});
  LinearSpringDashpot law;
  law.gamma_t = 0.2;
  System s = free_disks(disks, 10.0, law, 0.05);
  const double px = testing::momentum_x(s), py = testing::momentum_y(s);
  std::size_t contacts = 0;
  for (int k = 0; k < 20000; ++k) {
    step(s);
    contacts += s.last_contacts.contacts;
  }
  ASSERT_GT(contacts, 1000u);
  // Pairwise forces cancel to rounding: |p| ~ 0.1, 48 grains, 2e4 steps -> 1e-14.
  EXPECT_NEAR(testing::momentum_x(s), px, 1e-14);
  EXPECT_NEAR(testing::momentum_y(s), py, 1e-14);
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    EXPECT_GE(s.grains.x[i], 0.0);
    EXPECT_LT(s.grains.x[i], 10.0);
  }
}

TEST(Integrator, PeriodicWrappingIsTranslationInvariant) {
  // The same oblique collision in the middle of the box and straddling x = L.
  LinearSpringDashpot law;
  auto collide = [&](double shift) {
    System s = free_disks({{4.0 + shift, 1.0, 1.0, 0.01, 0.0, 0.0}, {5.05 + shift, 1.3, 0.9, -0.01, 0.0, 0.0}}, 10.0,
                          law, 0.02);
    for (int k = 0; k < 5000; ++k) step(s);
    return s;
  };
  const System a = collide(0.0), b = collide(5.5);  // b's pair straddles x = 10 = 0
  for (std::size_t i = 0; i < 2; ++i) {
    // Shifted coordinates round differently: agreement to 1e-9 of the velocities.
    EXPECT_NEAR(a.grains.vx[i], b.grains.vx[i], 1e-9 * std::abs(a.grains.vx[i]));
    EXPECT_NEAR(a.grains.vy[i], b.grains.vy[i], 1e-9 * std::abs(a.grains.vy[i]));
    EXPECT_NEAR(a.grains.omega[i], b.grains.omega[i], 1e-9 * std::abs(a.grains.omega[i]) + 1e-15);
    EXPECT_NEAR(b.grains.x[i], a.box.wrap(a.grains.x[i] + 5.5), 1e-9);
  }
  EXPECT_GT(std::abs(a.grains.vy[0]), 1e-4);  // they did collide
}

TEST(NeighbourList, CellListMatchesBruteForce) {
  System s = testing::small_layer();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (std::size_t i = 0; i < s.grains.free_count; ++i) {
    s.grains.x[i] = s.box.wrap(s.grains.x[i] + u(rng));
    s.grains.y[i] += u(rng);
  }
  for (double skin : {0.1, 0.3, 1.0}) {
    NeighbourList list;
    list.skin = skin;
    build_neighbour_list(list, s.grains, s.box, 2);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> listed;
    for (std::uint32_t i = 0; i < s.grains.size(); ++i)
      for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k)
        listed.emplace_back(std::min(i, list.partner[k]), std::max(i, list.partner[k]));
    // Brute force written out here, independent of the library's within(): every pair but
    // wall-wall closer than r_i + r_j + skin, x periodic (minimum image).
    const Grains& g = s.grains;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> expected;
    for (std::uint32_t i = 0; i < g.size(); ++i)
      for (std::uint32_t j = i + 1; j < g.size(); ++j) {
        if (i >= g.free_count && j >= g.free_count) continue;
        double dx = g.x[i] - g.x[j];
        dx -= s.box.length * std::round(dx / s.box.length);
        const double dy = g.y[i] - g.y[j], reach = g.radius[i] + g.radius[j] + skin;
        if (dx * dx + dy * dy < reach * reach) expected.emplace_back(i, j);
      }
    std::sort(listed.begin(), listed.end());
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(listed, expected) << "skin " << skin;
  }
}

TEST(NeighbourList, ARebuildOnTwoThreadsIsTheRebuildOnOne) {
  // 4800 jittered disks: large enough that the rebuild splits its rows over the threads.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Disk> disks;
  for (int row = 0; row < 60; ++row)
    for (int col = 0; col < 80; ++col)
      disks.push_back({col * 1.0 + 0.2 * u(rng), row * 1.0 + 0.2 * u(rng), 0.8 + 0.4 * u(rng)});
  System s = free_disks(disks, 80.0, LinearSpringDashpot{}, 0.05);
  for (double& lambda : s.list.spring) lambda = u(rng) < 0.5 ? 0.0 : u(rng);
  for (std::size_t i = 0; i < s.grains.size(); ++i) s.grains.x[i] = s.box.wrap(s.grains.x[i] + 0.05 * (u(rng) - 0.5));
  NeighbourList one = s.list, two = s.list;
  build_neighbour_list(one, s.grains, s.box, 1);
  build_neighbour_list(two, s.grains, s.box, 2);
  ASSERT_GT(one.partner.size(), 2 * disks.size());
  EXPECT_EQ(one.start, two.start);
  EXPECT_EQ(one.partner, two.partner);
  EXPECT_EQ(one.row, two.row);
  EXPECT_EQ(one.spring, two.spring);
  // Each entry's effective mass made at the build, by every member for its rows, as the
  // kernel's fallback computes it for a list read from a checkpoint (bitwise: one division).
  EXPECT_EQ(one.pair_mass, two.pair_mass);
  ASSERT_EQ(one.pair_mass.size(), one.partner.size());
  for (std::size_t k = 0; k < one.partner.size(); ++k)
    ASSERT_EQ(one.pair_mass[k],
              effective_mass(s.grains.inv_contact_mass[one.row[k]], s.grains.inv_contact_mass[one.partner[k]]));
  std::size_t kept = 0;
  for (double lambda : one.spring) kept += lambda != 0.0;
  EXPECT_GT(kept, one.spring.size() / 4) << "springs of pairs still listed are carried over";
  for (std::uint32_t i = 0; i < s.grains.size(); ++i)
    for (std::uint32_t k = one.start[i]; k < one.start[i + 1]; ++k) ASSERT_EQ(one.row[k], i);
}

TEST(NeighbourList, ATeamsSplitGivesEveryMemberTheSameCost) {
  // Rows of random length, half the entries touching: every member's cost (row_cost, and
  // buffer_sum_cost a listed row after the first member) within one row's cost of the others
  // on two members, two rows' on three (rows are not divided; each member before the last
  // ends at a row's end).
  std::mt19937_64 rng(4);
  NeighbourList list;
  list.start.push_back(0);
  for (int i = 0; i < 5000; ++i) {
    const auto entries = static_cast<std::uint32_t>(rng() % 8);
    for (std::uint32_t k = 0; k < entries; ++k) list.spring.push_back(rng() % 2 ? 0.1 : 0.0);
    list.partner.resize(list.spring.size(), 0);
    list.start.push_back(list.start.back() + entries);
  }
  const double largest_row = row_cost(7, 7) + buffer_sum_cost;
  for (int parts : {2, 3}) {
    balance_rows(list, parts);
    ASSERT_EQ(list.thread_rows.size(), static_cast<std::size_t>(parts) + 1);
    ASSERT_EQ(list.thread_rows.front(), 0u);
    ASSERT_EQ(list.thread_rows.back(), 5000u);
    std::vector<double> cost(static_cast<std::size_t>(parts), 0.0);
    for (int p = 0; p < parts; ++p)
      for (std::uint32_t i = list.thread_rows[p]; i < list.thread_rows[p + 1]; ++i) {
        std::size_t touching = 0;
        for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k) touching += list.spring[k] != 0.0;
        const std::uint32_t entries = list.start[i + 1] - list.start[i];
        cost[p] += row_cost(entries, touching) + (p > 0 && entries > 0 ? buffer_sum_cost : 0.0);
      }
    const auto [low, high] = std::minmax_element(cost.begin(), cost.end());
    EXPECT_LE(*high - *low, (parts - 1) * largest_row) << parts << " members";
    EXPECT_GT(*low, 0.9 * (cost[0] + cost[1]) / 2) << parts << " members";
  }
}

TEST(NeighbourList, SpringsSurviveRebuilds) {
  System s = testing::small_layer();
  s.loading.wall_velocity = 1e-3;
  s.top.vx = 1e-3;
  initialise_forces(s);
  for (int k = 0; k < 200; ++k) step(s);
  // Springs by pair before and after a forced rebuild.
  const auto before = testing::springs_of(s);
  ASSERT_FALSE(before.empty());
  build_neighbour_list(s.list, s.grains, s.box, 1);
  EXPECT_EQ(testing::springs_of(s), before);
}

TEST(SpatialSort, RelabelsTheSameStateAndStepsTheSame) {
  // Sorting free grains in cell order relabels them: by grain id, positions, velocities and
  // every contact's spring are unchanged, and 200 steps later the two systems agree to
  // rounding (force sums run in another order: 1e-12 of positions ~10).
  System a = testing::small_layer();
  a.loading.wall_velocity = 1e-3;
  a.top.vx = 1e-3;
  initialise_forces(a);
  for (int k = 0; k < 100; ++k) step(a);
  System b = a;
  sort_grains_spatially(b, 1);
  bool moved = false;
  for (std::size_t i = 0; i < b.grains.free_count; ++i) moved |= b.grains.id[i] != a.grains.id[i];
  EXPECT_TRUE(moved);  // the shear mixed the start order, so the sort changed it
  auto by_id = [](const System& q) {
    std::vector<std::array<double, 4>> v(q.grains.size());
    for (std::size_t i = 0; i < q.grains.size(); ++i)
      v[q.grains.id[i]] = {q.grains.x[i], q.grains.y[i], q.grains.vx[i], q.grains.omega[i]};
    return v;
  };
  auto springs_by_id = [](const System& q) {
    std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> v;
    for (std::uint32_t i = 0; i < q.grains.size(); ++i)
      for (std::uint32_t k = q.list.start[i]; k < q.list.start[i + 1]; ++k)
        if (q.list.spring[k] != 0.0) {
          const std::uint32_t p = q.grains.id[i], r = q.grains.id[q.list.partner[k]];
          v.emplace_back(std::min(p, r), std::max(p, r), q.list.spring[k]);
        }
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(by_id(a), by_id(b));
  const auto springs = springs_by_id(a);
  ASSERT_GT(springs.size(), 20u);
  EXPECT_EQ(springs_by_id(b), springs);
  for (int k = 0; k < 200; ++k) step(a), step(b);
  const auto pa = by_id(a), pb = by_id(b);
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_NEAR(pa[i][0], pb[i][0], 1e-12);
    EXPECT_NEAR(pa[i][1], pb[i][1], 1e-12);
  }
}

}  // namespace
}  // namespace gouge::dem
