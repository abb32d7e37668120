#pragma once
// Grains as a structure of arrays. Interior (free) grains come first, then the bottom wall's
// grains, then the top wall's. Wall grains are glued to their wall: the bottom wall is fixed,
// the top wall is one rigid body (see walls.hpp).
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace gouge::dem {

struct Grains {
  std::vector<double> x, y, vx, vy, omega, fx, fy, torque, radius, mass;
  /// 1/m for translation of free grains; 0 for wall grains (moved by their wall).
  std::vector<double> inv_mass;
  /// 1/I, I = m R^2 / 2 for disks; 0 for wall grains (walls do not rotate).
  std::vector<double> inv_inertia;
  /// Inverse of the mass a contact partner feels: 1/m for free grains, 1/M_wall for top-wall
  /// grains (the whole rigid wall moves), 0 for the fixed bottom wall (infinite mass).
  std::vector<double> inv_contact_mass;
  /// Identity of each grain: its index when the sample was built. Free grains are re-sorted in
  /// space now and then (spatial_sort.hpp); outputs that follow grains use the id.
  std::vector<std::uint32_t> id;

  std::size_t free_count = 0;    ///< grains [0, free_count) move individually
  std::size_t bottom_count = 0;  ///< then bottom wall grains
  std::size_t top_count = 0;     ///< then top wall grains

  std::size_t size() const { return x.size(); }
  std::size_t bottom_begin() const { return free_count; }
  std::size_t top_begin() const { return free_count + bottom_count; }
  bool is_wall(std::size_t i) const { return i >= free_count; }

  void resize(std::size_t n) {
    for (auto* v :
         {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia, &inv_contact_mass})
      v->assign(n, 0.0);
    id.resize(n);
    std::iota(id.begin(), id.end(), std::uint32_t{0});
  }
  /// Every per-grain array of doubles (for code that moves grains around).
  std::vector<std::vector<double>*> arrays() {
    return {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia, &inv_contact_mass};
  }
  std::vector<const std::vector<double>*> arrays() const {
    return {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia, &inv_contact_mass};
  }
};

}  // namespace gouge::dem
