// DEM throughput: particle-steps per second of a steadily sheared layer (RBC, I = 1e-2,
// N = 1e-4) over system size: ~1k (L = 48, H = 24), ~4.6k (L = 48, H = 96), the paper's scene
// (~9k, L = H = 96) and ~37k (the paper's sample tiled 4 times along the periodic x), on 1
// thread with and without the spatial sort of grains and on 2 threads; then LAMMPS
// (gran/hooke/history, fix rigid top wall, the same grains) on the same state, and the ratio.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/units.hpp"
#include "coupling/bench/bench.hpp"
#include "coupling/bench/plain_loop.hpp"
#include "coupling/io/checkpoint.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/shear_run.hpp"

namespace gouge {

namespace {

struct BenchScene {
  const char* name;
  double length, thickness;
  int tiles;  ///< copies of the prepared sample side by side along x
  std::uint64_t steps;
};

/// The system repeated `tiles` times along the periodic x axis (a valid packing: the sample is
/// periodic in x). Grain order: free, bottom, top, each tile after the other.
dem::System tiled(const dem::System& s, int tiles) {
  if (tiles <= 1) return s;
  dem::System t = s;
  const dem::Grains& g = s.grains;
  dem::Grains& h = t.grains;
  const std::size_t k = static_cast<std::size_t>(tiles);
  h.free_count = g.free_count * k;
  h.bottom_count = g.bottom_count * k;
  h.top_count = g.top_count * k;
  h.resize(g.size() * k);
  const auto from_arrays = g.arrays();
  const auto to_arrays = h.arrays();
  auto copy = [&](std::size_t from, std::size_t count, std::size_t to) {
    for (std::size_t c = 0; c < k; ++c)
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t src = from + i, dst = to + c * count + i;
        for (std::size_t a = 0; a < from_arrays.size(); ++a) (*to_arrays[a])[dst] = (*from_arrays[a])[src];
        h.x[dst] = g.x[src] + static_cast<double>(c) * s.box.length;
      }
  };
  copy(0, g.free_count, 0);
  copy(g.bottom_begin(), g.bottom_count, h.bottom_begin());
  copy(g.top_begin(), g.top_count, h.top_begin());
  t.box.length = s.box.length * static_cast<double>(k);
  t.top.offset_x.clear();
  for (std::size_t c = 0; c < k; ++c)
    for (double x : s.top.offset_x) t.top.offset_x.push_back(x + static_cast<double>(c) * s.box.length);
  t.top.mass = s.top.mass * static_cast<double>(k);
  for (std::size_t i = h.top_begin(); i < h.size(); ++i) h.inv_contact_mass[i] = 1.0 / t.top.mass;
  t.list = {};
  t.list.skin = s.list.skin;
  return t;
}

dem::DemScene bench_scene(const BenchScene& b) {
  dem::DemScene scene;
  scene.sample.layer.length = b.length;
  scene.sample.layer.thickness = b.thickness;
  scene.loading.mode = dem::LoadingMode::rate;
  scene.loading.normal_stress = 1e-4;
  scene.loading.inertial_number = 1e-2;
  return scene;
}

dem::System prepared(const dem::DemScene& scene) {
  const std::string path = io::sample_cache_path(scene.sample, io::default_cache_dir());
  if (std::filesystem::exists(path)) return io::load_sample(path);
  std::fprintf(stderr, "preparing %g x %g sample ...\n", scene.sample.layer.length, scene.sample.layer.thickness);
  dem::System s = dem::prepare_sample(scene.sample);
  io::save_sample(path, s);
  return s;
}

/// A copy of `run` on `threads` threads and `kernel`, warmed up by a fifth of `steps`.
dem::ShearRun warmed_copy(dem::ShearRun run, int threads, std::uint64_t steps, dem::ContactKernel kernel) {
  dem::use_threads(run.system, threads);
  run.system.workspace.kernel = kernel;
  dem::initialise_forces(run.system);
  dem::advance(run.system, steps / 5);
  return run;
}

/// Seconds per step after a warm-up, for a given thread count and contact kernel; a team's
/// phases added to `team` when given (dem::TeamTimes, timed in the same steps).
double time_steps(const dem::ShearRun& original, int threads, std::uint64_t steps, dem::ContactKernel kernel,
                  dem::TeamTimes* team = nullptr) {
  dem::ShearRun run = warmed_copy(original, threads, steps, kernel);
  run.system.time_team = team != nullptr;
  run.system.team_times = team ? *team : dem::TeamTimes{};
  const auto t0 = std::chrono::steady_clock::now();
  dem::advance(run.system, steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (team) *team = run.system.team_times;
  return seconds / static_cast<double>(steps);
}

/// The members' shares of their time in each phase of a team's steps, and the rebuilds'.
void print_team_times(const std::string& scene, const dem::TeamTimes& t, int rounds) {
  std::printf("%s, two threads, where each member's time went (summed over the %d rounds' timed steps):\n",
              scene.c_str(), rounds);
  static const char* const names[4] = {"sweep", "1st barrier", "band, walls", "2nd barrier"};
  for (std::size_t m = 0; m < t.member.size(); ++m) {
    double total = 0.0;
    for (double x : t.member[m]) total += x;
    if (!(total > 0.0)) continue;  // no steps timed
    std::printf("  member %zu: %.3f s;", m, total);
    for (std::size_t p = 0; p < 4; ++p) std::printf(" %s %.1f%%", names[p], 100.0 * t.member[m][p] / total);
    std::printf("\n");
  }
  std::printf("  the list's rebuilds between the team's stretches: %.3f s\n", t.rebuild);
}

/// What both cores give on independent work: two one-thread copies of `run` stepped at once
/// (each on its own thread, timed over the same stretch after its warm-up), their summed
/// particle-steps/s. Against one copy alone this is the most a team of two could gain on this
/// machine: the cores share the caches, the memory and (in a virtual machine) the host.
double two_copies_rate(const dem::ShearRun& run, std::uint64_t steps, dem::ContactKernel kernel) {
  std::atomic<int> warmed{0};
  double seconds[2] = {0.0, 0.0};
  auto copy_steps = [&](int k) {
    dem::ShearRun copy = warmed_copy(run, 1, steps, kernel);
    ++warmed;
    while (warmed.load() < 2) std::this_thread::yield();  // both start their timed steps together
    const auto t0 = std::chrono::steady_clock::now();
    dem::advance(copy.system, steps);
    seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::thread other(copy_steps, 1);
  copy_steps(0);
  other.join();
  const double work = static_cast<double>(run.system.grains.free_count * steps);
  return work / seconds[0] + work / seconds[1];
}

/// Write the prepared, sheared state as a LAMMPS data file + input; return particle-steps/s.
double lammps_rate(const dem::ShearRun& run, std::uint64_t steps, const std::string& dir) {
  const dem::System& s = run.system;
  const auto& g = s.grains;
  std::filesystem::create_directories(dir);
  {
    std::ofstream data(dir + "/data.gouge");
    data.precision(17);
    const double ylo = s.bottom_y - 2.0, yhi = s.top.y + 4.0;
    data << "gouge sample for LAMMPS\n\n" << g.size() << " atoms\n3 atom types\n\n";
    data << "0 " << s.box.length << " xlo xhi\n"
         << ylo << " " << yhi << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int type = i < g.bottom_begin() ? 3 : (i < g.top_begin() ? 1 : 2);  // free 3, bottom 1, top 2
      // sphere style: id type diameter density x y z. LAMMPS' read_data gives mass = density x
      // 4/3 pi R^3 also in 2D, so these grains weigh 2/3 of gouge's: immaterial for the
      // throughput measured here (the engine's deck, io/lammps_deck.cpp, writes gouge's masses).
      data << i + 1 << " " << type << " " << 2 * g.radius[i] << " " << units::grain_density << " " << g.x[i] << " "
           << g.y[i] << " 0\n";
    }
    data << "\nVelocities\n\n";
    for (std::size_t i = 0; i < g.size(); ++i)
      data << i + 1 << " " << g.vx[i] << " " << g.vy[i] << " 0 0 0 " << g.omega[i] << "\n";
  }
  {
    std::ofstream in(dir + "/in.gouge");
    in.precision(17);
    const auto& law = s.law;
    in << "units lj\ndimension 2\natom_style sphere\nboundary p f p\ncomm_modify vel yes\n"
       << "read_data data.gouge\n"
       << "group bottom type 1\ngroup top type 2\ngroup free type 3\n"
       << "neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes exclude type 1 1 exclude type 2 2 exclude type 1 "
          "2\n"
       << "pair_style gran/hooke/history " << law.kn << " " << law.kt << " " << law.gamma_n << " " << law.gamma_t << " "
       << law.mu_g << " 0\npair_coeff * *\n"
       << "timestep " << s.dt << "\n"
       << "fix integrate free nve/sphere disc\n"
       << "velocity top set " << s.loading.wall_velocity << " 0 0\n"
       << "fix load top aveforce NULL " << -s.loading.normal_stress * s.box.length / g.top_count << " NULL\n"
       << "fix topwall top rigid single force * off on off torque * off off off\n"
       << "fix wall2d all enforce2d\n"
       << "thermo 0\nrun " << steps << "\n";
  }
  const std::string cmd = "cd '" + dir + "' && lmp -in in.gouge -log log.lammps -screen none > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return -1.0;
  std::ifstream log(dir + "/log.lammps");
  std::string line;
  const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms)");
  std::smatch m;
  while (std::getline(log, line))
    if (std::regex_search(line, m, loop)) return static_cast<double>(g.free_count) * std::stod(m[3]) / std::stod(m[1]);
  return -1.0;
}

/// A whole `gouge dem` run as a process (this binary), its wall time and its step count.
struct WholeRun {
  double seconds = -1.0;
  std::uint64_t steps = 0;
};

WholeRun whole_run(const std::string& scene_path, const std::string& kernel, const std::string& threads,
                   const std::string& output) {
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  const std::string cmd = "'" + self + "' dem '" + scene_path + "' -o '" + output + "' --quiet --threads " + threads +
                          " --kernel " + kernel + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {};
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
  const int status = pclose(pipe);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::smatch m;
  if (status != 0 || !std::regex_search(text, m, std::regex(R"(steps=(\d+))"))) return {};
  return {seconds, std::stoull(m[1])};
}

/// The whole-run rows: `gouge dem` on the 4.8k-grain layer (sample from the cache) with each
/// kernel, against the plain loop on the same state, alternated over the rounds.
void whole_run_rows(const BenchOptions& o) {
  const BenchScene b{"L=48 H=96", 48, 96, 1, 0};
  const dem::DemScene scene = bench_scene(b);
  const dem::System sample = prepared(scene);
  const double strain = o.quick ? 0.02 : 1.0;
  const auto dir = std::filesystem::temp_directory_path() / "gouge-bench-whole";
  std::filesystem::create_directories(dir);
  const std::string scene_path = (dir / "scene.toml").string();
  std::ofstream(scene_path) << "[layer]\nlength = 48\nthickness = 96\n[loading]\nmode = \"rate\"\n"
                               "normal_stress = 1e-4\ninertial_number = 1e-2\n[run]\nstrain = "
                            << strain << "\n";
  const double n = static_cast<double>(sample.grains.free_count);
  const int rounds = o.quick ? 1 : 3;
  const dem::ContactKernel fast = dem::resolve_kernel(dem::ContactKernel::automatic);
  // Rows: (kernel, threads) of each whole run.
  const std::vector<std::pair<std::string, std::string>> variants = {
      {dem::kernel_name(fast), "1"}, {"scalar", "1"}, {dem::kernel_name(fast), "2"}, {dem::kernel_name(fast), "auto"}};
  std::vector<std::vector<double>> rates(variants.size());
  std::vector<double> plain_rates, plain_first_rates;
  std::uint64_t plain_first_steps = 0;
  std::uint64_t steps = 0;
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const WholeRun a = whole_run(scene_path, variants[v].first, variants[v].second, (dir / "run.h5").string());
      if (a.seconds <= 0) {
        std::printf("whole run: gouge dem failed (scene %s)\n", scene_path.c_str());
        return;
      }
      steps = a.steps;
      rates[v].push_back(n * static_cast<double>(a.steps) / a.seconds);
    }
    dem::ShearRun start = dem::start_shear(scene, sample, 1);
    // The plain loop over as many steps as the run's strain took, from the state the run starts
    // its strain at: it sorts no grains, so its memory order decays as the layer mixes, and a
    // shorter stretch would flatter it (its first steps are printed apart).
    const std::uint64_t plain_steps = o.quick ? std::min<std::uint64_t>(steps, 2000) : steps;
    const std::uint64_t first = std::min<std::uint64_t>(plain_steps, o.quick ? 1000 : 20000);
    const double first_seconds = bench::run_plain_loop(start.system, first);
    const double rest_seconds = plain_steps > first ? bench::run_plain_loop(start.system, plain_steps - first) : 0.0;
    plain_rates.push_back(n * static_cast<double>(plain_steps) / (first_seconds + rest_seconds));
    plain_first_rates.push_back(n * static_cast<double>(first) / first_seconds);
    plain_first_steps = first;
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  // The plain loop computes the same physics: after 200 steps from one state it is where the
  // engine is, to the round-off of another summation order.
  dem::ShearRun engine = dem::start_shear(scene, sample, 1), plain = engine;
  dem::advance(engine.system, 200);
  bench::run_plain_loop(plain.system, 200);
  double worst = 0.0;
  for (std::size_t i = 0; i < engine.system.grains.free_count; ++i)
    worst = std::max(worst, std::abs(engine.system.grains.y[i] - plain.system.grains.y[i]));
  const double plain_rate = median(plain_rates);
  // The run also steps the settling under N (dem::settling_steps) before its strain counts.
  const std::uint64_t settling = dem::settling_steps(scene.loading.normal_stress, engine.system.dt);
  const double all_steps = static_cast<double>(steps + settling) / static_cast<double>(steps);
  std::printf(
      "\nwhole gouge dem runs (%s, %.0f grains, strain %g = %llu steps; process wall time with the sample read\n"
      "from the cache, the settling under N, the measurements and the result written; auto includes its trial),\n"
      "against the plain loop (coupling/bench/plain_loop.hpp, steps only, 1 thread) from the same state for as\n"
      "many steps as the strain took, medians of\n"
      "%d alternating rounds; plain loop vs engine after 200 steps: max |dy| = %.1e d; 'all steps' counts\n"
      "the %llu steps of the settling under N beside the strain's\n",
      b.name, n, strain, static_cast<unsigned long long>(steps), rounds, worst,
      static_cast<unsigned long long>(settling));
  std::printf("%-30s %13s %11s %15s %11s\n", "", "p-steps/s", "/ plain", "all steps p-s/s", "/ plain");
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const std::string label = "gouge dem, " + variants[v].first + ", threads " + variants[v].second;
    std::printf("%-30s %13.3e %11.2f %15.3e %11.2f\n", label.c_str(), median(rates[v]), median(rates[v]) / plain_rate,
                all_steps * median(rates[v]), all_steps * median(rates[v]) / plain_rate);
  }
  std::printf("%-30s %13.3e %11.2f %15.3e %11.2f\n", "plain loop", plain_rate, 1.0, plain_rate, 1.0);
  const std::string first_label = "plain loop, first " + std::to_string(plain_first_steps) + " steps";
  std::printf("%-30s %13.3e %11.2f\n", first_label.c_str(), median(plain_first_rates),
              median(plain_first_rates) / plain_rate);
}

}  // namespace

int run_dem_bench(const BenchOptions& o) {
  const BenchScene scenes[] = {{"L=48 H=24", 48, 24, 1, o.quick ? 1000u : 20000u},
                               {"L=48 H=96", 48, 96, 1, o.quick ? 300u : 6000u},
                               {"paper L=96 H=96", 96, 96, 1, o.quick ? 200u : 4000u},
                               {"L=384 H=96 (4x)", 96, 96, 4, o.quick ? 100u : 1500u}};
  const bool lammps = !o.skip_reference && std::system("command -v lmp > /dev/null 2>&1") == 0;
  const dem::ContactKernel fast = dem::resolve_kernel(dem::ContactKernel::automatic);
  std::printf(
      "gouge bench dem: RBC I=1e-2 N=1e-4, dt=0.08, skin 0.3, particle-steps/s (free grains x steps / wall s),\n"
      "medians of %d alternating rounds; '1 thread' and '2 threads' with the %s kernel, 'scalar' the portable\n"
      "kernel on 1 thread (the same numbers bit for bit)\n",
      o.quick ? 1 : 5, dem::kernel_name(fast).c_str());
  std::printf("%-16s %6s %11s %11s %7s %11s %7s %11s %9s %9s\n", "scene", "grains", "1 thread", "scalar", "1t/sc",
              "2 threads", "2/1", "LAMMPS 1c", "gouge/L", "ns/p-step");
  struct {
    std::string scene;
    double copies = 0.0, two_one = 0.0;
    dem::TeamTimes team;
  } ceiling;
  for (const auto& b : scenes) {
    const dem::DemScene scene = bench_scene(b);
    dem::ShearRun run = dem::start_shear(scene, tiled(prepared(scene), b.tiles), 1);
    // Shear into flow before timing (the neighbour list and contacts of a flowing layer, with
    // the grain order mixed by the flow as in a long run).
    for (std::uint64_t k = 0; k < 2 * b.steps; ++k) dem::step(run.system);
    const double n = static_cast<double>(run.system.grains.free_count);
    // The machine is shared: alternate the variants and LAMMPS five times and quote medians,
    // so that a slow spell hits all of them alike.
    const int rounds = o.quick ? 1 : 5;
    std::vector<double> ones, scalars, twos, refs, copies;
    const bool paper = std::string(b.name).rfind("paper", 0) == 0;  // the scene of the two-thread target
    dem::TeamTimes team_times;
    for (int r = 0; r < rounds; ++r) {
      ones.push_back(n / time_steps(run, 1, b.steps, fast));
      scalars.push_back(n / time_steps(run, 1, b.steps, dem::ContactKernel::scalar));
      twos.push_back(n / time_steps(run, 2, b.steps, fast, paper ? &team_times : nullptr));
      if (paper) copies.push_back(two_copies_rate(run, b.steps, fast) / ones.back());
      if (lammps)
        refs.push_back(
            lammps_rate(run, b.steps, (std::filesystem::temp_directory_path() / "gouge-bench-lammps").string()));
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const double one = median(ones), plain = median(scalars), two = median(twos),
                 ref = refs.empty() ? -1.0 : median(refs);
    std::printf("%-16s %6.0f %11.3e %11.3e %7.2f %11.3e %7.2f ", b.name, n, one, plain, one / plain, two, two / one);
    if (ref > 0)
      std::printf("%11.3e %9.2f %9.1f\n", ref, one / ref, 1e9 / one);
    else
      std::printf("%11s %9s %9.1f\n", "n/a", "n/a", 1e9 / one);
    if (!copies.empty()) ceiling = {b.name, median(copies), two / one, team_times};
    std::fflush(stdout);
  }
  if (!ceiling.scene.empty())
    std::printf(
        "%s: two one-thread copies stepped at once %.3fx one alone (the ratio in each round, median of %d,\n"
        "each round's beside its one-thread run): the most a team of two can gain here; two threads on one run\n"
        "reached %.3fx, %.0f%% of it\n",
        ceiling.scene.c_str(), ceiling.copies, o.quick ? 1 : 5, ceiling.two_one,
        100.0 * ceiling.two_one / ceiling.copies);
  if (!ceiling.scene.empty()) print_team_times(ceiling.scene, ceiling.team, o.quick ? 1 : 5);
  if (!lammps && !o.skip_reference) std::printf("(LAMMPS not found: `scripts/setup.sh --bench` installs it)\n");
  whole_run_rows(o);
  return 0;
}

int run_bench(const BenchOptions& o) {
  if (o.what == "continuum") return run_continuum_bench(o);
  if (o.what == "precision") return run_precision_bench(o);
  if (o.what == "stability") return run_stability_map(o);
  if (o.what == "sweep") return run_sweep_bench(o);
  if (o.what == "fit") return run_fit_bench(o);
  return run_dem_bench(o);
}

}  // namespace gouge
