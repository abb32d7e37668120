#include "dem/measurements.hpp"

#include <cmath>

#include "dem/slab_geometry.hpp"

namespace gouge::dem {

SlabGrid make_slab_grid(double bottom, double thickness, double target_width) {
  SlabGrid grid;
  grid.bottom = bottom;
  grid.count = static_cast<std::size_t>(std::max(1L, std::lround(thickness / target_width)));
  grid.width = thickness / static_cast<double>(grid.count);
  return grid;
}

SlabGrid slab_grid_between_walls(const System& s, std::size_t count) {
  SlabGrid grid;
  grid.bottom = s.bottom_y;
  grid.count = std::max<std::size_t>(1, count);
  grid.width = s.thickness() / static_cast<double>(grid.count);
  return grid;
}

std::vector<double> SlabSample::velocity() const {
  std::vector<double> v(free_area.size(), 0.0);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = free_area[k] > 0.0 ? area_velocity[k] / free_area[k] : 0.0;
  return v;
}

std::vector<double> SlabSample::porosity(double slab_area) const {
  std::vector<double> p(solid_area.size(), 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = 1.0 - solid_area[k] / slab_area;
  return p;
}

double global_porosity(const System& s, double wall_exclusion) {
  const Grains& g = s.grains;
  const double y0 = s.bottom_y + wall_exclusion, y1 = s.top.y - wall_exclusion;
  if (y1 <= y0) return 0.0;
  double solid = 0.0;
  for (std::size_t i = 0; i < g.free_count; ++i) solid += disk_band_area(g.y[i], g.radius[i], y0, y1);
  return 1.0 - solid / (s.box.length * (y1 - y0));
}

SeriesSample measure_series(const System& s, double strain, double wall_exclusion) {
  const Grains& g = s.grains;
  SeriesSample out;
  out.time = s.time;
  out.strain = strain;
  out.top_velocity_x = s.top.vx;
  out.thickness = s.thickness();
  out.shear_stress_boundary = -s.top.contact_fx / s.box.length;
  out.normal_stress_boundary = s.top.contact_fy / s.box.length;
  out.friction_boundary = out.shear_stress_boundary / s.loading.normal_stress;
  out.porosity = global_porosity(s, wall_exclusion);
  double mass = 0.0, momentum = 0.0, bottom_v = 0.0, top_v = 0.0;
  std::size_t bottom_n = 0, top_n = 0;
  for (std::size_t i = 0; i < g.free_count; ++i) {
    mass += g.mass[i];
    momentum += g.mass[i] * g.vx[i];
    if (g.y[i] < s.bottom_y + 1.5) {
      bottom_v += g.vx[i];
      ++bottom_n;
    }
    if (g.y[i] > s.top.y - 1.5) {
      top_v += g.vx[i];
      ++top_n;
    }
  }
  out.com_velocity_x = mass > 0.0 ? momentum / mass : 0.0;
  out.first_layer_bottom_vx = bottom_n ? bottom_v / static_cast<double>(bottom_n) : 0.0;
  out.first_layer_top_vx = top_n ? top_v / static_cast<double>(top_n) : 0.0;
  double kinetic = 0.0;
  for (std::size_t i = 0; i < g.free_count; ++i)
    kinetic +=
        0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + 0.5 * g.omega[i] * g.omega[i] / g.inv_inertia[i];
  out.kinetic_energy = kinetic;
  return out;
}

SlabSample measure_slabs(const System& s, const SlabGrid& grid, const ContactRecord& record) {
  const Grains& g = s.grains;
  const std::size_t n = grid.count;
  SlabSample out;
  for (auto* v : {&out.solid_area, &out.free_area, &out.area_velocity, &out.stress_xy, &out.stress_yy})
    v->assign(n, 0.0);
  auto slab_range = [&](double lo, double hi, std::size_t& k0, std::size_t& k1) {
    const double a = (lo - grid.bottom) / grid.width, b = (hi - grid.bottom) / grid.width;
    k0 = static_cast<std::size_t>(std::max(0.0, std::floor(a)));
    k1 = static_cast<std::size_t>(std::max(0.0, std::min(static_cast<double>(n), std::floor(b) + 1.0)));
  };
  auto slab_lo = [&](std::size_t k) { return grid.bottom + static_cast<double>(k) * grid.width; };
  // Areas and area-weighted velocity.
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::size_t k0, k1;
    slab_range(g.y[i] - g.radius[i], g.y[i] + g.radius[i], k0, k1);
    for (std::size_t k = k0; k < k1 && k < n; ++k) {
      const double a = disk_band_area(g.y[i], g.radius[i], slab_lo(k), slab_lo(k) + grid.width);
      out.solid_area[k] += a;
      if (i < g.free_count) {
        out.free_area[k] += a;
        out.area_velocity[k] += a * g.vx[i];
      }
    }
  }
  // Contact stress, branch vectors split over slabs.
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t e = s.list.start[i]; e < s.list.start[i + 1]; ++e) {
      const double fx = record.fx[e], fy = record.fy[e];
      if (fx == 0.0 && fy == 0.0) continue;
      const std::size_t j = s.list.partner[e];
      const double ly = g.y[j] - g.y[i];
      std::size_t k0, k1;
      slab_range(std::min(g.y[i], g.y[j]), std::max(g.y[i], g.y[j]), k0, k1);
      for (std::size_t k = k0; k < k1 && k < n; ++k) {
        const double share = segment_band_fraction(g.y[i], g.y[j], slab_lo(k), slab_lo(k) + grid.width);
        out.stress_xy[k] += share * fx * ly;
        out.stress_yy[k] -= share * fy * ly;
      }
    }
  // Kinetic stress from fluctuations about each slab's mean (grains by centre).
  std::vector<double> m(n, 0.0), mvx(n, 0.0), mvy(n, 0.0), mvxvy(n, 0.0), mvyvy(n, 0.0);
  for (std::size_t i = 0; i < g.free_count; ++i) {
    const double a = (g.y[i] - grid.bottom) / grid.width;
    if (a < 0.0 || a >= static_cast<double>(n)) continue;
    const auto k = static_cast<std::size_t>(a);
    m[k] += g.mass[i];
    mvx[k] += g.mass[i] * g.vx[i];
    mvy[k] += g.mass[i] * g.vy[i];
    mvxvy[k] += g.mass[i] * g.vx[i] * g.vy[i];
    mvyvy[k] += g.mass[i] * g.vy[i] * g.vy[i];
  }
  const double slab_area = s.box.length * grid.width;
  for (std::size_t k = 0; k < n; ++k) {
    if (m[k] > 0.0) {
      out.stress_xy[k] -= mvxvy[k] - mvx[k] * mvy[k] / m[k];
      out.stress_yy[k] += mvyvy[k] - mvy[k] * mvy[k] / m[k];
    }
    out.stress_xy[k] /= slab_area;
    out.stress_yy[k] /= slab_area;
  }
  return out;
}

}  // namespace gouge::dem
