#pragma once
// Small hand-made systems for DEM tests: free disks in a periodic box, no walls.
#include <cstdint>
#include <tuple>
#include <vector>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/system.hpp"

namespace gouge::dem::testing {

struct Disk {
  double x, y, diameter, vx = 0.0, vy = 0.0, omega = 0.0;
};

inline System free_disks(const std::vector<Disk>& disks, double box_length, const LinearSpringDashpot& law, double dt) {
  System s;
  s.box.length = box_length;
  s.law = law;
  s.dt = dt;
  Grains& g = s.grains;
  g.free_count = disks.size();
  g.resize(disks.size());
  for (std::size_t i = 0; i < disks.size(); ++i) {
    g.x[i] = s.box.wrap(disks[i].x);
    g.y[i] = disks[i].y;
    g.radius[i] = 0.5 * disks[i].diameter;
    g.mass[i] = units::disk_mass(disks[i].diameter);
    g.inv_mass[i] = 1.0 / g.mass[i];
    g.inv_inertia[i] = 2.0 / (g.mass[i] * g.radius[i] * g.radius[i]);
    g.inv_contact_mass[i] = 1.0 / g.mass[i];
    g.vx[i] = disks[i].vx;
    g.vy[i] = disks[i].vy;
    g.omega[i] = disks[i].omega;
  }
  initialise_forces(s);
  return s;
}

/// Listed pairs with a tangential spring, as (i, j, lambda) in list order.
inline std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> springs_of(const System& s) {
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> v;
  for (std::uint32_t i = 0; i + 1 < s.list.start.size(); ++i)
    for (std::uint32_t k = s.list.start[i]; k < s.list.start[i + 1]; ++k)
      if (s.list.spring[k] != 0.0) v.emplace_back(i, s.list.partner[k], s.list.spring[k]);
  return v;
}

inline double momentum_x(const System& s) {
  double p = 0;
  for (std::size_t i = 0; i < s.grains.free_count; ++i) p += s.grains.mass[i] * s.grains.vx[i];
  return p;
}
inline double momentum_y(const System& s) {
  double p = 0;
  for (std::size_t i = 0; i < s.grains.free_count; ++i) p += s.grains.mass[i] * s.grains.vy[i];
  return p;
}

}  // namespace gouge::dem::testing

#include "dem/preparation.hpp"
#include "dem/scene.hpp"

namespace gouge::dem::testing {

/// A small prepared layer (cached in memory per size and seed) for tests that need walls.
inline const System& small_layer(double length = 12.0, double thickness = 10.0, std::uint64_t seed = 7) {
  struct Entry {
    double length, thickness;
    std::uint64_t seed;
    System system;
  };
  static std::vector<Entry> cache;
  for (const auto& e : cache)
    if (e.length == length && e.thickness == thickness && e.seed == seed) return e.system;
  SampleSpec spec;
  spec.layer.length = length;
  spec.layer.thickness = thickness;
  spec.seed = seed;
  cache.push_back({length, thickness, seed, prepare_sample(spec)});
  return cache.back().system;
}

}  // namespace gouge::dem::testing
