#include "coupling/bench/plain_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "dem/contact_law.hpp"

namespace gouge::bench {

namespace {

struct PairList {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<double> spring;
  std::vector<double> x_ref, y_ref;
};

void rebuild(PairList& list, const dem::System& s) {
  const dem::Grains& g = s.grains;
  const std::size_t n = g.size();
  const double skin = s.list.skin;
  const double reach = 2.0 * *std::max_element(g.radius.begin(), g.radius.end()) + skin;
  const double y_min = *std::min_element(g.y.begin(), g.y.end());
  const int nx = std::max(1, static_cast<int>(s.box.length / reach));
  const int ny = static_cast<int>((*std::max_element(g.y.begin(), g.y.end()) - y_min) / reach) + 1;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx * ny));
  for (std::uint32_t i = 0; i < n; ++i) {
    const int cx = std::min(nx - 1, static_cast<int>(s.box.wrap(g.x[i]) / (s.box.length / nx)));
    const int cy = std::min(ny - 1, static_cast<int>((g.y[i] - y_min) / reach));
    cells[static_cast<std::size_t>(cy * nx + cx)].push_back(i);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (int cy = 0; cy < ny; ++cy)
    for (int cx = 0; cx < nx; ++cx)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          const int ky = cy + oy, kx = (cx + ox + nx) % nx;
          if (ky < 0 || ky >= ny || (nx < 3 && ox != 0 && kx == cx)) continue;
          if (nx == 2 && ox == 1) continue;  // the left and right neighbours coincide
          for (std::uint32_t i : cells[static_cast<std::size_t>(cy * nx + cx)])
            for (std::uint32_t j : cells[static_cast<std::size_t>(ky * nx + kx)]) {
              if (j <= i || (g.is_wall(i) && g.is_wall(j))) continue;
              const double dx = s.box.min_image(g.x[j] - g.x[i]), dy = g.y[j] - g.y[i];
              const double r = g.radius[i] + g.radius[j] + skin;
              if (dx * dx + dy * dy < r * r) pairs.emplace_back(i, j);
            }
        }
  std::sort(pairs.begin(), pairs.end());
  std::vector<double> spring(pairs.size(), 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto at = std::lower_bound(list.pairs.begin(), list.pairs.end(), pairs[k]);
    if (at != list.pairs.end() && *at == pairs[k])
      spring[k] = list.spring[static_cast<std::size_t>(at - list.pairs.begin())];
  }
  list.pairs = std::move(pairs);
  list.spring = std::move(spring);
  list.x_ref = g.x;
  list.y_ref = g.y;
}

bool moved_half_skin(const PairList& list, const dem::System& s) {
  const dem::Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = s.box.min_image(g.x[i] - list.x_ref[i]), dy = g.y[i] - list.y_ref[i];
    if (dx * dx + dy * dy > 0.25 * s.list.skin * s.list.skin) return true;
  }
  return false;
}

void forces(PairList& list, dem::System& s) {
  dem::Grains& g = s.grains;
  std::fill(g.fx.begin(), g.fx.end(), 0.0);
  std::fill(g.fy.begin(), g.fy.end(), 0.0);
  std::fill(g.torque.begin(), g.torque.end(), 0.0);
  for (std::size_t k = 0; k < list.pairs.size(); ++k) {
    const auto [i, j] = list.pairs[k];
    const double dx = s.box.min_image(g.x[j] - g.x[i]), dy = g.y[j] - g.y[i];
    const double reach = g.radius[i] + g.radius[j], dist = std::sqrt(dx * dx + dy * dy);
    if (dist >= reach) {
      list.spring[k] = 0.0;
      continue;
    }
    const double nx = dx / dist, ny = dy / dist, overlap = reach - dist;
    const double dvx = g.vx[j] - g.vx[i], dvy = g.vy[j] - g.vy[i];
    const double arm_i = g.radius[i] - 0.5 * overlap, arm_j = g.radius[j] - 0.5 * overlap;
    const double vt = -dvx * ny + dvy * nx - (arm_i * g.omega[i] + arm_j * g.omega[j]);
    const double m_eff = dem::effective_mass(g.inv_contact_mass[i], g.inv_contact_mass[j]);
    const double fn = dem::normal_force(s.law, overlap, dvx * nx + dvy * ny, m_eff);
    const dem::TangentialContact t = dem::tangential_force(s.law, list.spring[k], vt, s.dt, fn, m_eff);
    list.spring[k] = t.displacement;
    const double fx = -fn * nx - t.force * ny, fy = -fn * ny + t.force * nx;
    g.fx[i] += fx;
    g.fy[i] += fy;
    g.torque[i] += arm_i * t.force;
    g.fx[j] -= fx;
    g.fy[j] -= fy;
    g.torque[j] += arm_j * t.force;
  }
  s.top.contact_fx = s.top.contact_fy = 0.0;
  for (std::size_t i = g.top_begin(); i < g.size(); ++i) s.top.contact_fy += g.fy[i];
}

void kick(dem::System& s) {
  dem::Grains& g = s.grains;
  const double h = 0.5 * s.dt;
  for (std::size_t i = 0; i < g.free_count; ++i) {
    g.vx[i] += h * g.fx[i] * g.inv_mass[i];
    g.vy[i] += h * g.fy[i] * g.inv_mass[i];
    g.omega[i] += h * g.torque[i] * g.inv_inertia[i];
  }
  s.top.vy += h * (s.top.contact_fy - s.loading.normal_stress * s.box.length) / s.top.mass;
  s.top.vx = s.loading.wall_velocity;
}

void drift(dem::System& s) {
  dem::Grains& g = s.grains;
  for (std::size_t i = 0; i < g.free_count; ++i) {
    g.x[i] = s.box.wrap(g.x[i] + s.dt * g.vx[i]);
    g.y[i] += s.dt * g.vy[i];
  }
  s.top.displacement_x += s.dt * s.top.vx;
  s.top.y += s.dt * s.top.vy;
  for (std::size_t k = 0, i = g.top_begin(); i < g.size(); ++i, ++k) {
    g.x[i] = s.box.wrap(s.top.offset_x[k] + s.top.displacement_x);
    g.y[i] = s.top.y;
    g.vx[i] = s.top.vx;
    g.vy[i] = s.top.vy;
  }
}

}  // namespace

double run_plain_loop(dem::System& s, std::uint64_t steps) {
  PairList list;
  const auto t0 = std::chrono::steady_clock::now();
  rebuild(list, s);
  // The engine's springs of the current contacts, so that the two start from one state.
  for (std::size_t k = 0; k < list.pairs.size(); ++k) {
    const auto [i, j] = list.pairs[k];
    for (std::uint32_t e = s.list.start[i]; e < s.list.start[i + 1]; ++e)
      if (s.list.partner[e] == j) list.spring[k] = s.list.spring[e];
  }
  for (std::uint64_t step = 0; step < steps; ++step) {
    kick(s);
    drift(s);
    if (moved_half_skin(list, s)) rebuild(list, s);
    forces(list, s);
    kick(s);
    s.time += s.dt;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace gouge::bench
