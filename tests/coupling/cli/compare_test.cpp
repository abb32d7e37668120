// `compare` of a continuum result against itself, and `--model auto`'s choice.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "continuum/model_choice.hpp"
#include "coupling/cli/compare_command.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/runs/continuum_run.hpp"
#include "temp_dir.hpp"

namespace gouge {
namespace {

TEST(Compare, ContinuumResultAgainstItselfAndAgainstAKnownOffset) {
  // Against itself: zero difference over every slab (the count is asserted, so an empty
  // comparison cannot pass). Then the stored velocity shifted by 0.01 V in every slab: the RMS
  // of v/V is exactly 0.01 over the same slabs.
  Scene scene = parse_scene("[layer]\nthickness = 24\n[loading]\ninertial_number = 3e-2\n[model]\ncells = 128\n");
  const ContinuumRun run = run_continuum(scene, std::nullopt, false);
  ASSERT_EQ(run.state, "steady");
  const std::string path = testing::temp_file("self.h5");
  write_continuum_result(path, to_toml(scene), run);
  CompareOptions o;
  o.input = path;
  const Comparison c = compare(o);
  EXPECT_EQ(c.profile_points, run.profile.y.size());
  EXPECT_NEAR(c.profile_rms, 0.0, 1e-12);
  EXPECT_NEAR(c.model_friction, c.reference_friction, 1e-12);
  EXPECT_NEAR(c.model_tail[0].length, c.reference_tail[0].length, 1e-9);
  EXPECT_EQ(c.reference_regime, "distributed");
  {
    io::H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    io::H5Handle set(H5Dopen2(file, "/profiles/velocity_x", H5P_DEFAULT));
    std::vector<double> v = run.profile.velocity;
    for (double& x : v) x += 0.01 * run.profile.wall_velocity;
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  }
  const Comparison shifted = compare(o);
  EXPECT_EQ(shifted.profile_points, run.profile.y.size());
  EXPECT_NEAR(shifted.profile_rms, 0.01, 1e-9);
}

TEST(ModelAuto, CheaperChoiceIsWithinTheStatedAccuracyOfTheFullModel) {
  // Thick layers at moderate I: auto picks the local law; check it against NGF, the full
  // model, on the quantity asked (mu for RBC, V for SBC).
  int cheaper = 0;
  for (const char* drive : {"inertial_number = 5e-2", "inertial_number = 2e-2"}) {
    for (double H : {200.0, 400.0}) {
      Scene scene = parse_scene("[layer]\nthickness = " + std::to_string(H) + "\n[loading]\n" + drive +
                                "\n[model]\nkind = \"auto\"\ncells = 400\nwall_condition = \"dirichlet\"\n");
      const ContinuumRun chosen = run_continuum(scene, std::nullopt, false);
      const ContinuumRun full = run_continuum(scene, continuum::ModelKind::ngf, false);
      ASSERT_EQ(full.state, "steady");
      if (chosen.model == continuum::ModelKind::local) {
        ++cheaper;
        EXPECT_NEAR(chosen.profile.friction / full.profile.friction, 1.0, scene.model.auto_accuracy) << chosen.reason;
      }
    }
  }
  for (double mu : {0.32, 0.40}) {
    Scene scene =
        parse_scene("[layer]\nthickness = 300\n[loading]\nmode = \"stress\"\nstress_ratio = " + std::to_string(mu) +
                    "\n[model]\nkind = \"auto\"\ncells = 600\n");
    const ContinuumRun chosen = run_continuum(scene, std::nullopt, false);
    const ContinuumRun full = run_continuum(scene, continuum::ModelKind::ngf, false);
    if (chosen.model == continuum::ModelKind::local) {
      ++cheaper;
      EXPECT_NEAR(chosen.profile.wall_velocity / full.profile.wall_velocity, 1.0, scene.model.auto_accuracy)
          << chosen.reason;
    }
  }
  EXPECT_GE(cheaper, 2);  // the test must exercise the cheap branch
  // Below I_c the localizing model is taken only when its friction meets the accuracy against
  // Eq. 5: at H = 48, I = 1e-3 it gives 0.291 where Eq. 5 gives 0.261 (11%): refused at 2%,
  // taken at 20%.
  const std::string slow_toml =
      "[layer]\nthickness = 48\n[loading]\ninertial_number = 1e-3\n[model]\nkind = \"auto\"\n";
  const ContinuumRun strict = run_continuum(parse_scene(slow_toml), std::nullopt, false);
  EXPECT_NE(strict.model, continuum::ModelKind::localizing) << strict.reason;
  EXPECT_NE(strict.reason.find("misses Eq. 5"), std::string::npos) << strict.reason;
  const ContinuumRun loose = run_continuum(parse_scene(slow_toml, {"model.auto_accuracy=0.2"}), std::nullopt, false);
  EXPECT_EQ(loose.model, continuum::ModelKind::localizing) << loose.reason;
  const double eq5 = continuum::friction(continuum::FrictionLaw{}, 1e-3);
  EXPECT_LT(std::abs(loose.profile.friction - eq5) / eq5, 0.2);
  // Whatever auto picks for mu meets the accuracy against NGF on the same scene.
  const ContinuumRun full = run_continuum(parse_scene(slow_toml), continuum::ModelKind::ngf, false);
  if (strict.model == continuum::ModelKind::local) {
    EXPECT_LT(std::abs(strict.profile.friction - full.profile.friction) / full.profile.friction, 0.02);
  }
  Scene near = parse_scene("[loading]\nmode = \"stress\"\nstress_ratio = 0.262\n[model]\nkind = \"auto\"\n");
  EXPECT_NE(run_continuum(near, std::nullopt, false).reason.find("only the DEM"), std::string::npos);
}

}  // namespace
TEST(ContinuumRun, StoppedMeansSlowerThanTheStatedThreshold) {
  // Below yield with dirichlet walls the steady SBC state creeps (walls feed fluidity): I is
  // small but never exactly 0. It is "stopped" when I < 1e-5 (the DEM's stop threshold), and
  // "steady" above yield. (With the default wall fluidity 1e-4 the creep at mu = 0.2 is
  // I ~ 3e-4: steady; with 1e-6, ~3e-6: stopped.)
  Scene below = parse_scene(
      "[layer]\nthickness = 48\n[loading]\nmode = \"stress\"\nstress_ratio = 0.20\n[model]\nkind = \"ngf\"\n"
      "wall_condition = \"dirichlet\"\nwall_fluidity = 1e-6\n");
  const ContinuumRun creep = run_continuum(below, std::nullopt, false);
  ASSERT_GT(creep.profile.wall_velocity, 0.0);  // a creep, not an exact zero
  EXPECT_LT(creep.profile.inertial_number, 1e-5);
  EXPECT_EQ(creep.state, "stopped");
  Scene above = parse_scene("[layer]\nthickness = 48\n[loading]\nmode = \"stress\"\nstress_ratio = 0.30\n");
  EXPECT_EQ(run_continuum(above, std::nullopt, false).state, "steady");
}

TEST(ContinuumRun, SummaryPorosityWeighsCellsByHeight) {
  // Two cells of heights 1 and 3 (centres 0.5 and 2.5), porosities 0.1 and 0.3: the layer's
  // porosity is (0.1 x 1 + 0.3 x 3) / 4 = 0.25 (a plain mean of cells would say 0.2).
  continuum::SteadyProfile p;
  p.thickness = 4.0;
  p.y = {0.5, 2.5};
  p.porosity = {0.1, 0.3};
  EXPECT_NEAR(summary_porosity(p, 0.0), 0.25, 1e-15);
  // Excluding 0.5 at each wall: 0.5 of the first cell and 2.5 of the second.
  EXPECT_NEAR(summary_porosity(p, 0.5), (0.1 * 0.5 + 0.3 * 2.5) / 3.0, 1e-15);
}

TEST(ContinuumRun, SummaryPorosityOfEqualCellsAsFromTheirCentres) {
  // A steady grid (cell_width set) takes the cells inside the window whole and cuts the two at
  // its ends; without cell_width the same profile takes its edges from the centres. Equal to
  // round-off (1e-15 relative: a few ulp of sums of 37 terms in another order) for windows
  // cutting cells anywhere, on an edge, inside one cell, and empty; the exact value of a
  // window of whole cells; the first and last cell weighed by their cut heights.
  continuum::SteadyProfile p;
  p.thickness = 96.0;
  const int n = 37;
  p.cell_width = p.thickness / n;
  for (int k = 0; k < n; ++k) {
    p.y.push_back((k + 0.5) * p.cell_width);
    p.porosity.push_back(0.19 + 0.001 * ((k * 7) % 11));
  }
  continuum::SteadyProfile from_centres = p;
  from_centres.cell_width = 0;
  for (double exclusion : {0.0, 1.0, 6.0, 10.0 * p.cell_width, 4.0 * p.cell_width + 1e-3, 47.0, 47.9, 48.0, 50.0}) {
    const double a = summary_porosity(p, exclusion), b = summary_porosity(from_centres, exclusion);
    EXPECT_NEAR(a, b, 1e-15 * b) << "exclusion " << exclusion;
  }
  double whole = 0;
  for (int k = 10; k < n - 10; ++k) whole += p.porosity[k];
  EXPECT_NEAR(summary_porosity(p, 10.0 * p.cell_width), whole / (n - 20), 1e-15);
  // 1 at each wall: 1 of cell 0 (of height 2.59) and of cell 36 cut off, 1.59 of each kept.
  const double kept = p.cell_width - 1.0;
  double inner = 0;
  for (int k = 1; k < n - 1; ++k) inner += p.porosity[k] * p.cell_width;
  EXPECT_NEAR(summary_porosity(p, 1.0), (inner + kept * (p.porosity[0] + p.porosity[n - 1])) / (p.thickness - 2.0),
              1e-15);
  EXPECT_EQ(summary_porosity(p, 50.0), 0.0);  // nothing inside: 0, not NaN
  EXPECT_EQ(summary_porosity(p, 48.0), 0.0);
}

TEST(ModelAuto, TheWallTailEstimateCountsEachWallAndIgnoresANeumannWallsFluidity) {
  // Two dirichlet walls of equal g_w carry twice the tail share of one; a neumann wall adds
  // nothing, whatever fluidity value it holds (it is not used).
  using namespace continuum;
  Column c = make_column(Laws{}, ModelSpec{}, 1e-4, 48.0);
  c.bottom.kind = c.top.kind = WallKind::dirichlet;
  c.bottom.fluidity = c.top.fluidity = 4e-4;
  const double both = wall_tail_share(c, 0.30);
  ASSERT_GT(both, 0.0);
  c.bottom.kind = WallKind::neumann;
  EXPECT_NEAR(wall_tail_share(c, 0.30), 0.5 * both, 1e-15 * both);
  c.bottom.fluidity = 1.0;  // unused by a neumann wall
  EXPECT_NEAR(wall_tail_share(c, 0.30), 0.5 * both, 1e-15 * both);
}

}  // namespace gouge
