// Slab geometry and stresses: exact areas, static equilibrium, sheared layer vs wall force.
#include "dem/measurements.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dem/integrator.hpp"
#include "dem/run_summary.hpp"
#include "dem/shear_run.hpp"
#include "dem/slab_geometry.hpp"
#include "test_systems.hpp"

namespace gouge::dem {
namespace {

TEST(SlabGeometry, DiskAreasOverSlabsAddUpExactly) {
  const double r = 0.55, yc = 3.3;
  double total = 0;
  for (int k = 0; k < 10; ++k) total += disk_band_area(yc, r, 0.5 * k, 0.5 * (k + 1));
  EXPECT_NEAR(total, units::pi * r * r, 1e-14);
  // Half disk below its centre line; a thin band through the centre is ~ 2 r h.
  EXPECT_NEAR(disk_band_area(yc, r, -10, yc), 0.5 * units::pi * r * r, 1e-14);
  EXPECT_NEAR(disk_band_area(yc, r, yc - 1e-4, yc + 1e-4), 2 * r * 2e-4, 1e-10);
  EXPECT_DOUBLE_EQ(segment_band_fraction(0.0, 2.0, 0.5, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(segment_band_fraction(1.0, 1.0, 0.5, 1.5), 1.0);
}

TEST(Stress, StaticLayerCarriesTheWallLoadInEverySlab) {
  // In static equilibrium sigma_yy is uniform and equal to the applied N (exactly, up to the
  // residual motion left by settling).
  System s = testing::small_layer(24.0, 16.0);
  s.loading.normal_stress = 1e-4;
  initialise_forces(s);
  settle(s, 1e-4, 0.05, 200000);
  ContactRecord record;
  step(s, &record);
  const SlabGrid grid = make_slab_grid(s.bottom_y, s.thickness());
  const SlabSample slabs = measure_slabs(s, grid, record);
  for (std::size_t k = 1; k + 1 < grid.count; ++k) EXPECT_NEAR(slabs.stress_yy[k], 1e-4, 2e-6) << "slab " << k;
  EXPECT_NEAR(s.top.contact_fy / s.box.length, 1e-4, 1e-6);
}

TEST(Stress, ShearedLayerContactStressEqualsWallForcePerLength) {
  // Steady RBC shear: time averages of the layer's shear stress (contact + kinetic) and of
  // the top wall's contact force per length agree; the difference is the change of the
  // layer's x-momentum moment over the run divided by its duration, which averages out.
  DemScene scene;
  scene.sample.layer = {20.0, 12.0};
  scene.loading.normal_stress = 1e-4;
  scene.loading.inertial_number = 5e-2;
  scene.run.strain = 4.0;
  ShearRun run = start_shear(scene, testing::small_layer(20.0, 12.0), 1);
  RunObserver quiet;
  run_shear(run, quiet);
  double wall = 0, layer = 0;
  std::size_t n = 0;
  const std::size_t first = run.series.size() / 4;  // skip start-up
  for (std::size_t k = first; k < run.series.size(); ++k, ++n) wall += run.series[k].shear_stress_boundary;
  wall /= n;
  // Blocks hold sums of slab stresses; average over slabs and samples from the same start.
  std::size_t samples = 0;
  for (std::size_t b = first / scene.run.samples_per_block; b < run.blocks.size(); ++b) {
    for (double v : run.blocks[b].stress_xy) layer += v;
    samples += run.blocks[b].samples;
  }
  layer /= static_cast<double>(samples * run.grid.count);
  // 3%: the statistical error of both means over 3 strains is about 1% (block errors).
  EXPECT_NEAR(layer / wall, 1.0, 0.03);
  const RunSummary summary = summarise(run);
  const double bulk_I = summary.bulk_shear_rate.value / std::sqrt(scene.loading.normal_stress / units::grain_density);
  std::printf("mu = %.4f (wall); Eq. 5 at the nominal I = 5e-2: %.4f, at the bulk I = %.4f: %.4f\n",
              wall / scene.loading.normal_stress, 0.258 + 0.85 * std::pow(5e-2, 0.81), bulk_I,
              0.258 + 0.85 * std::pow(bulk_I, 0.81));
  // Against the paper's Eq. 5 at the layer's own bulk I: a 12 d layer between glued-grain walls
  // sits a few hundredths below it (0.311 against 0.336 when written; the H = 48 calibration,
  // data/walls, is within 0.01). 0.04 is that offset with room for the run's ~1% statistical
  // error, and still catches a stress off by a factor, a sign or a missing kinetic part.
  EXPECT_NEAR(wall / scene.loading.normal_stress, 0.258 + 0.85 * std::pow(bulk_I, 0.81), 0.04);
}

}  // namespace
}  // namespace gouge::dem
