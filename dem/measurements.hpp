#pragma once
// What the DEM measures (paper Sects. 2-6): boundary stresses, global porosity, centre-of-mass
// velocity, kinetic energy (time series), and slab profiles of velocity, porosity and stress.
//
// Conventions. Heights are measured from the bottom wall's centre line; the thickness H is the
// distance between the two walls' centre lines. stress_xy is the shear stress that drives the
// layer (positive when the top wall moves in +x) and stress_yy is compressive-positive, so the
// friction is stress_xy / stress_yy. The slab stress is the contact part, sum over contacts of
// F_i (x) l (branch vector l = r_j - r_i, split over slabs by the share of its height in each),
// plus the kinetic part from velocity fluctuations about the slab's mean velocity, per area.
#include <cstddef>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/system.hpp"

namespace gouge::dem {

struct SeriesSample {
  double time = 0.0;
  double strain = 0.0;  ///< top-wall displacement / H
  double top_velocity_x = 0.0;
  double thickness = 0.0;               ///< H
  double shear_stress_boundary = 0.0;   ///< sigma_xy(H) = -F_x(contacts on top wall) / L
  double normal_stress_boundary = 0.0;  ///< sigma_yy(H) = F_y(contacts on top wall) / L
  double friction_boundary = 0.0;       ///< sigma_xy(H) / N
  double porosity = 0.0;                ///< global, excluding `wall_exclusion` d near each wall
  double com_velocity_x = 0.0;          ///< mass-weighted mean x velocity of free grains
  double kinetic_energy = 0.0;
  double first_layer_bottom_vx = 0.0;  ///< mean vx of free grains centred within 1.5 d of the bottom line
  double first_layer_top_vx = 0.0;     ///< the same at the top wall
};

/// Slabs of (nearly) 2 d covering the layer from the bottom wall line to the top wall line.
/// A run keeps the slab count fixed and places the slabs anew at every sample between the
/// walls' actual positions (slab k covers [k, k+1] H(t) / count): a dilating or compacting
/// layer is always covered exactly, and no slab lies beyond a wall.
struct SlabGrid {
  double bottom = 0.0;  ///< height of the bottom wall line
  double width = 2.0;
  std::size_t count = 0;
  double centre(std::size_t k) const { return (static_cast<double>(k) + 0.5) * width; }
};
SlabGrid make_slab_grid(double bottom, double thickness, double target_width = 2.0);
/// `count` equal slabs between the walls of `s` as they are now.
SlabGrid slab_grid_between_walls(const System& s, std::size_t count);

/// One instantaneous profile, per slab.
struct SlabSample {
  std::vector<double> solid_area;            ///< area of all grains (walls included) inside the slab
  std::vector<double> free_area;             ///< area of free grains inside the slab
  std::vector<double> area_velocity;         ///< sum of (area inside slab) x vx over free grains
  std::vector<double> stress_xy, stress_yy;  ///< per slab area
  std::vector<double> velocity() const;      ///< area-weighted vx
  std::vector<double> porosity(double slab_area) const;
};

double global_porosity(const System& s, double wall_exclusion);
SeriesSample measure_series(const System& s, double strain, double wall_exclusion);
/// Needs the contact forces of the current step (compute_contact_forces with a record).
SlabSample measure_slabs(const System& s, const SlabGrid& grid, const ContactRecord& record);

}  // namespace gouge::dem
