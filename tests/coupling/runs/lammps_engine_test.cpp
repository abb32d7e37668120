// LAMMPS as a second engine (coupling/runs/lammps_run.hpp): the deck reproduces gouge's model
// step by step, the converter reads LAMMPS' own files consistently, and both engines give the
// same steady friction, porosity and inertial number on one sample (RBC and SBC).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "coupling/io/lammps_deck.hpp"
#include "coupling/io/lammps_output.hpp"
#include "coupling/runs/lammps_run.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/run_summary.hpp"

namespace gouge {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gouge-lammps-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

dem::DemScene small_scene(dem::LoadingMode mode) {
  dem::DemScene scene;
  scene.run.samples_per_block = 10;
  scene.sample.layer = {40.0, 16.0};
  scene.sample.seed = 3;
  scene.loading.mode = mode;
  scene.loading.normal_stress = 1e-3;
  if (mode == dem::LoadingMode::rate) {
    scene.loading.inertial_number = 0.1;
  } else {
    scene.loading.stress_ratio = 0.36;  // about the RBC friction at I = 0.1: starts near steady
    scene.run.initial_inertial_number = 0.1;
  }
  return scene;
}

/// The sample both engines shear. Without the slow pre-shear: the sample then starts near the
/// flow state of I = 0.1 (porosity ~0.19 rather than the dense ~0.187), so that 8 strains are
/// mostly steady flow; the engines are compared on the flow, not on the dilation out of a
/// dense start (measured: from the dense start 8 strains kept 870 samples, 6.8 independent).
const dem::System& prepared_sample() {
  static const dem::System sample = [] {
    dem::SampleSpec spec = small_scene(dem::LoadingMode::rate).sample;
    spec.preshear_slow_strain = 0.0;
    return dem::prepare_sample(spec);
  }();
  return sample;
}

/// Largest difference of positions and velocities of free grains between gouge's state and a
/// LAMMPS frame, relative to the wall velocity for velocities.
struct Difference {
  double position = 0.0, velocity = 0.0;
};
Difference compare(const dem::System& s, const io::DumpFrame& frame, double velocity_scale) {
  Difference d;
  const std::size_t id = frame.column("id"), x = frame.column("x"), y = frame.column("y"), vx = frame.column("vx"),
                    vy = frame.column("vy");
  for (std::size_t r = 0; r < frame.rows; ++r) {
    const auto i = static_cast<std::size_t>(frame.at(r, id)) - 1;
    if (s.grains.is_wall(i)) continue;
    d.position = std::max({d.position, std::abs(s.box.min_image(frame.at(r, x) - s.grains.x[i])),
                           std::abs(frame.at(r, y) - s.grains.y[i])});
    d.velocity = std::max({d.velocity, std::abs(frame.at(r, vx) - s.grains.vx[i]) / velocity_scale,
                           std::abs(frame.at(r, vy) - s.grains.vy[i]) / velocity_scale});
  }
  return d;
}

/// gouge and LAMMPS from one started state, `steps` steps each; the LAMMPS frame at `steps`
/// against gouge's state. `edit` may change the LAMMPS input before it runs.
Difference step_by_step(dem::LoadingMode mode, std::uint64_t steps, const std::string& name,
                        const std::function<std::string(std::string)>& edit = {}) {
  dem::ShearRun run = dem::start_shear(small_scene(mode), prepared_sample(), 1);
  // LAMMPS cannot be handed the contacts' tangential springs: both start without them.
  std::fill(run.system.list.spring.begin(), run.system.list.spring.end(), 0.0);
  run.system.sort_every = 0;  // keep gouge's grain order = LAMMPS' atom ids
  dem::initialise_forces(run.system);
  const std::string dir = scratch(name);
  dem::ShearRun deck_run = run;
  deck_run.sample_interval = steps;
  io::LammpsDeckOptions options;
  options.max_steps = steps;
  io::write_lammps_deck(deck_run, dir, options);
  if (edit) {
    std::ifstream in(dir + "/in.lmp");
    std::stringstream text;
    text << in.rdbuf();
    std::ofstream(dir + "/in.lmp") << edit(text.str());
  }
  const LammpsOutcome outcome = launch_lammps(dir, 1);
  EXPECT_EQ(outcome.exit_status, 0) << "see " << dir << "/log.lammps";
  dem::advance(run.system, steps);
  io::DumpReader reader(io::lammps_frame_path(dir, io::LammpsFiles::grains, steps));
  io::DumpFrame frame;
  EXPECT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.step, steps);
  const Difference d = compare(run.system, frame, std::max(run.system.loading.wall_velocity, run.system.top.vx));
  fs::remove_all(dir);
  return d;
}

TEST(LammpsEngine, BinaryIsInstalled) {
  // scripts/setup.sh installs Debian's lammps; without it every test below would fail anyway.
  ASSERT_TRUE(lammps_available()) << "no " << lammps_binary() << " on PATH";
}

// The deck is gouge's model: 300 steps (2.7 collision times) from one state, the trajectories
// differ by round-off grown by the contact dynamics and by the one term the engines write
// differently (LAMMPS' slip velocity uses R, gouge's R - delta/2: a relative 1e-3 of the rolling
// part at N = 1e-3). Measured: 2e-9 d in position and 3e-6 of V in velocity (RBC), SBC alike.
// Tolerances: 1e-7 d and 1e-4 V. A 1% change of kt in the LAMMPS input moves them to 2e-7 d and
// 4e-4 V, so the check separates a faithful deck from a slightly wrong one.
// The deck is gouge's model: from one state (grains start without rotation and, in both,
// without tangential springs), gouge and LAMMPS agree to round-off after one step (measured
// 3e-17 d, 4e-15 of V), and then drift apart from the second step, when the grains turn and the
// one term the engines write differently enters (LAMMPS' slip velocity uses the arm R, gouge's
// R - delta/2: a relative 1e-3 of the rolling part at N = 1e-3), amplified by the contact
// dynamics. Measured after 10 steps: 1.7e-8 d and 4.2e-6 V (RBC), 3.8e-8 d and 4.9e-6 V (SBC).
// Tolerances 2e-7 d and 3e-5 V. A 1% change of kt in the LAMMPS input gives 7.9e-7 d and
// 1.6e-4 V, of gamma_n 1.1e-6 d and 1.1e-4 V, and dropping the non-attractive clamp
// (limit_damping) 4.3e-5 d and 4.0e-3 V: each fails the check, which the mutants below assert.
TEST(LammpsEngine, DeckReproducesGougeStepByStep) {
  const Difference one = step_by_step(dem::LoadingMode::rate, 1, "one");
  EXPECT_LT(one.position, 1e-14);
  EXPECT_LT(one.velocity, 1e-12);
  const Difference rbc = step_by_step(dem::LoadingMode::rate, 10, "rbc");
  EXPECT_LT(rbc.position, 2e-7);
  EXPECT_LT(rbc.velocity, 3e-5);
  const Difference sbc = step_by_step(dem::LoadingMode::stress, 10, "sbc");
  EXPECT_LT(sbc.position, 2e-7);
  EXPECT_LT(sbc.velocity, 3e-5);
  const std::pair<const char*, const char*> mutants[] = {
      {"linear_history 0.5 ", "linear_history 0.505 "}, {"hooke 1 0.5 ", "hooke 1 0.505 "}, {" limit_damping", ""}};
  for (const auto& mutant : mutants) {
    const std::string from = mutant.first, to = mutant.second;  // (clang: no capture of bindings)
    const Difference wrong = step_by_step(dem::LoadingMode::rate, 10, "mutant", [&](std::string text) {
      const std::string changed = std::regex_replace(text, std::regex(from), to);
      EXPECT_NE(changed, text) << from << " is not in the deck";
      return changed;
    });
    EXPECT_TRUE(wrong.position > 2e-7 || wrong.velocity > 3e-5)
        << "the deck with '" << from << "' -> '" << to << "' went unnoticed: " << wrong.position << " d, "
        << wrong.velocity << " V";
  }
}

/// Both engines on the same started run; returns (gouge, lammps) summaries.
std::pair<dem::RunSummary, dem::RunSummary> both_engines(dem::LoadingMode mode, double strain, const std::string& name,
                                                         std::string* folder = nullptr) {
  dem::DemScene scene = small_scene(mode);
  scene.run.strain = strain;
  // The engines are compared by their means within their errors, which the autocorrelation
  // time makes honest however short the run; 8 strains of this 16 d layer hold 11-18
  // independent porosity samples, fewer than the default 20 a reference run must have.
  scene.run.steady_min_samples = 10;
  const dem::ShearRun start = dem::start_shear(scene, prepared_sample(), 1);
  dem::RunObserver none;
  dem::ShearRun own = start;
  dem::run_shear(own, none);
  dem::ShearRun other = start;
  LammpsOptions options;
  options.folder = scratch(name);
  options.keep_dumps = folder != nullptr;
  const LammpsOutcome outcome = run_lammps_shear(other, options, none);
  EXPECT_EQ(outcome.exit_status, 0);
  EXPECT_GT(outcome.frames, 40u);
  if (folder)
    *folder = options.folder;
  else
    fs::remove_all(options.folder);
  const dem::RunSummary a = dem::summarise(own), b = dem::summarise(other);
  return {a, b};
}

double combined(double a, double b) { return std::sqrt(a * a + b * b); }

// Steady state, one sample of ~640 grains (L = 40, H = 16), 8 strains at I = 0.1 under RBC.
// Both runs are chaotic realisations of the same model, so their means differ by their
// statistical errors; the stated tolerance on top covers the model differences listed in
// docs/lammps.md (slip arm; LAMMPS starts without the settled contacts' springs) and the
// batch errors' own uncertainty: 3 combined standard errors + 0.01 in mu, + 0.002 in phi.
// Measured: mu 0.3661 +- 0.0110 (gouge) and 0.3587 +- 0.0120 (LAMMPS), phi 0.21705 +- 0.00072
// and 0.21856 +- 0.00124.
TEST(LammpsEngine, RateControlledFrictionAndPorosityAgree) {
  std::string folder;
  const auto [own, other] = both_engines(dem::LoadingMode::rate, 8.0, "rbc-steady", &folder);
  EXPECT_EQ(std::string(dem::to_string(own.state)), "steady") << own.reason;
  EXPECT_EQ(std::string(dem::to_string(other.state)), "steady") << other.reason;
  EXPECT_NEAR(other.inertial_number.value, own.inertial_number.value, 0.02 * own.inertial_number.value);
  EXPECT_NEAR(other.friction.value, own.friction.value, 3 * combined(own.friction.error, other.friction.error) + 0.01);
  EXPECT_NEAR(other.porosity.value, own.porosity.value, 3 * combined(own.porosity.error, other.porosity.error) + 0.002);
  EXPECT_EQ(other.velocity_x.size(), own.velocity_x.size());

  // The converter's contacts against LAMMPS' own sum of forces on the top wall: the contact
  // forces it reads (pair/local, normal + tangential on the first atom) add up to what the
  // wall feels. pair/local re-evaluates the dashpot with end-of-step velocities, so the sums
  // differ by a little: measured at most 1.3% of N L over 1622 frames (tolerance 2%); a sign
  // error would make them differ by 2 N L.
  std::ifstream data(folder + "/data.lmp");
  std::vector<int> type(1, 0);
  for (std::string line; std::getline(data, line);) {
    if (line.rfind("Atoms", 0) == 0) {
      std::getline(data, line);
      while (std::getline(data, line) && !line.empty()) {
        std::istringstream row(line);
        int id = 0, t = 0;
        row >> id >> t;
        type.resize(std::max<std::size_t>(type.size(), id + 1));
        type[id] = t;
      }
      break;
    }
  }
  const io::ColumnFile walls = io::read_column_file(folder + "/walls.txt");
  io::DumpFrame frame;
  const double load = 1e-3 * 40.0;  // N L
  std::size_t checked = 0;
  double worst = 0.0;
  for (const auto& row : walls.rows) {
    const auto step = static_cast<std::uint64_t>(row[0]);
    if (step == 0) continue;
    const std::string path = io::lammps_frame_path(folder, io::LammpsFiles::contacts, step);
    if (!fs::exists(path)) break;  // the frames after the run's end
    io::DumpReader contacts(path);
    ASSERT_TRUE(contacts.next(frame));
    ASSERT_EQ(frame.step, step);
    double fx = 0.0, fy = 0.0;
    for (std::size_t r = 0; r < frame.rows; ++r) {
      const auto a = static_cast<std::size_t>(frame.at(r, 0)), b = static_cast<std::size_t>(frame.at(r, 1));
      const double px = frame.at(r, 2) + frame.at(r, 4), py = frame.at(r, 3) + frame.at(r, 5);
      if (type[a] == 3) fx += px, fy += py;
      if (type[b] == 3) fx -= px, fy -= py;
    }
    worst = std::max({worst, std::abs(fx - row[5]) / load, std::abs(fy - (row[6] + load)) / load});
    ++checked;
  }
  EXPECT_GT(checked, 500u);
  EXPECT_LT(worst, 0.02);
  fs::remove_all(folder);
}

// SBC at tau / N = 0.36 from I = 0.1, 8 strains: the answer is I (and phi); tolerances as above,
// with 5% of I for the model differences. Measured: I 0.0956 +- 0.0008 (gouge) and
// 0.1015 +- 0.0010 (LAMMPS), 4.5 combined errors apart: the wall velocity's batch errors over 16
// blocks underrate its slow fluctuations in so thin a layer (a 6% change of I is a change of
// 0.006 in mu along Eq. 5); phi 0.21896 +- 0.00110 and 0.21818 +- 0.00089.
TEST(LammpsEngine, StressControlledInertialNumberAndPorosityAgree) {
  const auto [own, other] = both_engines(dem::LoadingMode::stress, 8.0, "sbc-steady");
  EXPECT_NE(std::string(dem::to_string(other.state)), "failed");
  EXPECT_DOUBLE_EQ(other.friction.value, 0.36);
  EXPECT_NEAR(other.inertial_number.value, own.inertial_number.value,
              3 * combined(own.inertial_number.error, other.inertial_number.error) + 0.05 * own.inertial_number.value);
  EXPECT_NEAR(other.porosity.value, own.porosity.value, 3 * combined(own.porosity.error, other.porosity.error) + 0.002);
}

}  // namespace
}  // namespace gouge
