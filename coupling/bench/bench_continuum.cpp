// Continuum work-precision beside SciPy (bench/continuum_scipy.py) on the same equations and
// grid: Kamrin-Koval NGF, Eq. 5, N = 1e-4, H = 96, A = 0.7, dirichlet g_w = 1e-4. gouge computes
// every error, its own and SciPy's, against one reference per problem: the closed form for the
// steady problems (the error is then the grid's, the same for both codes at the same cells), a
// tight-tolerance gouge integration for the start-up (the error is then the integrator's).
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "continuum/steady_solver.hpp"
#include "continuum/transient_solver.hpp"
#include "continuum/vector_pow.hpp"
#include "coupling/bench/bench.hpp"
#include "coupling/io/data_files.hpp"
#include "coupling/io/scene_file.hpp"
#include "coupling/runs/continuum_run.hpp"
#include "coupling/runs/continuum_sweep.hpp"

namespace gouge {

namespace {

using namespace continuum;

/// CPU seconds of the calling thread so far.
double thread_cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class F>
double median_seconds(F&& f, int repeat) {
  // CPU time of this thread, as SciPy's side takes process_time(); each sample times a batch
  // of calls long enough (>= 1 ms) that the clock's own cost does not count.
  const auto cpu = thread_cpu_now;
  const double probe0 = cpu();
  f();
  const double once = std::max(cpu() - probe0, 1e-7);
  const int batch = std::max(1, static_cast<int>(1e-3 / once));
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k) {
    const double t0 = cpu();
    for (int b = 0; b < batch; ++b) f();
    t.push_back((cpu() - t0) / batch);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// One line of the SciPy script: problem, setting (cells or rtol), seconds, answers.
struct ScipyRow {
  std::string problem;
  double setting = 0, seconds = 0;
  std::vector<double> answers;
};

std::vector<ScipyRow> scipy_rows(bool quick) {
  std::vector<ScipyRow> out;
  const std::string script = io::data_file("continuum_scipy.py", "bench/continuum_scipy.py");
  if (std::system("/usr/bin/python3 -c 'import scipy' > /dev/null 2>&1") != 0) return out;
  const std::string cmd = "/usr/bin/python3 " + script + (quick ? " --quick" : "");
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return out;
  char buffer[1024];
  while (std::fgets(buffer, sizeof buffer, pipe.get())) {
    std::istringstream line(buffer);
    ScipyRow row;
    line >> row.problem;
    if (row.problem == "sweep") {
      line >> row.seconds;
    } else {
      line >> row.setting >> row.seconds;
      for (double x; line >> x;) row.answers.push_back(x);
    }
    if (line.fail() && !line.eof()) continue;
    out.push_back(row);
  }
  return out;
}

const ScipyRow* find_row(const std::vector<ScipyRow>& rows, const std::string& problem, double setting) {
  for (const auto& r : rows)
    if (r.problem == problem && std::abs(r.setting - setting) <= 1e-9 * std::abs(setting)) return &r;
  return nullptr;
}

Column bench_column(int cells) {
  Column c;
  c.law = local_law(Laws{}, ModelSpec{});
  c.normal_stress = 1e-4;
  c.thickness = 96.0;
  c.cells = cells;
  c.bottom.fluidity = c.top.fluidity = 1e-4;
  return c;
}

/// The reference the steady SBC rows are measured against: the plain loop one writes by hand
/// for this problem (kamrin_koval, equal dirichlet walls, fixed mu): Newton on F(g) = A^2 lap g
/// - |mu - mu_s| (g - g_loc) with the ghost g_w, the tridiagonal Jacobian and a Thomas
/// elimination, to the same scaled residual (1e-10). Returns V = mu h sum g.
double plain_newton_thomas_sbc(const Column& c, double mu, std::vector<double>& g, std::vector<double>& work) {
  const int n = c.cells;
  const double h = c.cell_width(), d = c.diffusivity() / (h * h);
  const double coop = std::abs(mu - c.law.friction.mu_qs), g_loc = local_fluidity(c.law, mu, c.normal_stress);
  const double g_w = c.bottom.fluidity, g_ref = fluidity_scale(c, mu);
  const double fscale = 1.0 / (g_ref * (d + coop + 1e-3));
  g.assign(n, std::max(g_loc, 1e-3 * g_ref));
  work.resize(2 * static_cast<std::size_t>(n));
  double* f = work.data();
  double* c_prime = f + n;
  for (int iteration = 0; iteration < 50; ++iteration) {
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      const double below = j > 0 ? g[j - 1] : 2.0 * g_w - g[j], above = j + 1 < n ? g[j + 1] : 2.0 * g_w - g[j];
      f[j] = d * (below - 2.0 * g[j] + above) - coop * (g[j] - g_loc);
      worst = std::max(worst, std::abs(f[j] * fscale));
    }
    if (worst <= 1e-10) break;
    // Thomas on J dg = f: off-diagonals d, diagonal -2d - coop (-3d - coop at the walls).
    auto diagonal = [&](int j) { return -2.0 * d - coop - (j == 0 || j + 1 == n ? d : 0.0); };
    double denominator = diagonal(0);
    c_prime[0] = d / denominator;
    f[0] /= denominator;
    for (int j = 1; j < n; ++j) {
      denominator = diagonal(j) - d * c_prime[j - 1];
      c_prime[j] = d / denominator;
      f[j] = (f[j] - d * f[j - 1]) / denominator;
    }
    for (int j = n - 2; j >= 0; --j) f[j] -= c_prime[j] * f[j + 1];
    for (int j = 0; j < n; ++j) g[j] -= f[j];
  }
  double total = 0.0;
  for (double x : g) total += x;
  return mu * h * total;
}

/// The top friction at t = 1, 10, 100, 1000 inertial times (outputs fall on them exactly).
std::vector<double> startup_frictions(const TransientResult& r, double t_inertial) {
  std::vector<double> out;
  for (double t : {1.0, 10.0, 100.0, 1000.0})
    for (std::size_t k = 0; k < r.time.size(); ++k)
      if (std::abs(r.time[k] - t * t_inertial) <= 1e-9 * t * t_inertial) {
        out.push_back(r.friction_boundary[k]);
        break;
      }
  return out;
}

double worst_relative(const std::vector<double>& a, const std::vector<double>& reference) {
  if (a.size() != reference.size()) return NAN;
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - reference[k]) / reference[k]);
  return worst;
}

/// SciPy's time at a given error, interpolated log-log between the SciPy points that bracket
/// it; NAN outside SciPy's range (no extrapolation).
double time_at_error(std::vector<std::pair<double, double>> points, double error) {
  std::sort(points.begin(), points.end());
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const auto [e0, t0] = points[k];
    const auto [e1, t1] = points[k + 1];
    if (error >= e0 && error <= e1 && e0 > 0) {
      const double w = e1 > e0 ? std::log(error / e0) / std::log(e1 / e0) : 0.0;
      return std::exp(std::log(t0) + w * std::log(t1 / t0));
    }
  }
  return NAN;
}

void print_ratio(double scipy_seconds, double gouge_seconds) {
  if (std::isfinite(scipy_seconds))
    std::printf(" %10.1f\n", scipy_seconds / gouge_seconds);
  else
    std::printf(" %10s\n", "n/a");
}

}  // namespace

/// The bench's 256-cell steady SBC problem (bench_column, mu = 0.30) as a scene file's text.
const char* const command_line_scene =
    "[layer]\nlength = 48\nthickness = 96\n[loading]\nmode = \"stress\"\nnormal_stress = 1e-4\n"
    "stress_ratio = 0.30\n[model]\nkind = \"ngf\"\ncells = 256\n";

/// The cpu_seconds `gouge solve` reports for that scene in fresh processes (this binary), each
/// a first solve in its process; empty when the command fails.
std::vector<double> fresh_process_cpu_seconds(int processes) {
  const auto dir = std::filesystem::temp_directory_path() / "gouge-bench-solve";
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "scene.toml").string(), result = (dir / "result.h5").string();
  std::ofstream(scene) << command_line_scene;
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  const std::string cmd = "'" + self + "' solve '" + scene + "' -o '" + result + "' --quiet 2>&1";
  std::vector<double> out;
  for (int k = 0; k < processes; ++k) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
    if (!pipe) return {};
    std::string text;
    char buffer[1024];
    while (std::fgets(buffer, sizeof buffer, pipe.get())) text += buffer;
    const std::size_t at = text.find("cpu=");
    if (at == std::string::npos) return {};
    out.push_back(std::strtod(text.c_str() + at + 4, nullptr));
  }
  return out;
}

/// Minor page faults of the calling thread so far.
long thread_minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

/// CPU seconds per page of the first write to each of `pages` pages of a fresh anonymous
/// mapping (the kernel's fault and, in a virtual machine, the host's share of it).
double first_touch_seconds(std::size_t pages) {
  const std::size_t page = 4096;
  void* memory = mmap(nullptr, pages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) return NAN;
  auto* bytes = static_cast<volatile char*>(memory);
  const double t0 = thread_cpu_now();
  for (std::size_t k = 0; k < pages; ++k) bytes[k * page] = 1;
  const double seconds = thread_cpu_now() - t0;
  munmap(memory, pages * page);
  return seconds / static_cast<double>(pages);
}

/// What a first solve pays that a later one does not, in rows against the core solve: the
/// solve on a thread new to this process (its workspace made, its memory new to the process;
/// the code already run), the first write to a fresh page, and a read of the thread's CPU
/// clock (run_continuum reads it twice: its cpu_seconds).
void cold_path_rows(const Scene& scene, double core_seconds, double& check) {
  double seconds = NAN;
  long faults = 0;
  std::thread([&] {
    const long f0 = thread_minor_faults();
    const ContinuumRun run = run_continuum(scene, std::nullopt, false);
    faults = thread_minor_faults() - f0;
    seconds = run.cpu_seconds;
  }).join();
  check += seconds;
  std::printf("%-62s %10.3e %9.2f   (%ld minor page faults; one thread)\n",
              "run_continuum on a new thread (workspace, memory new; code run)", seconds, seconds / core_seconds,
              faults);
  const double touch = first_touch_seconds(64);
  std::printf("%-62s %10.3e %9.2f   (64 pages of a new mapping)\n", "first write to a page new to the process", touch,
              touch / core_seconds);
  const double clock_read = median_seconds([&] { check += 1e-30 * thread_cpu_now(); }, 11);
  std::printf("%-62s %10.3e %9.2f   (a system call; run_continuum makes two)\n", "a read of the thread's CPU clock",
              clock_read, clock_read / core_seconds);
}

/// The command line's path against the core solve (the 256-cell 'gouge s' of the SBC table),
/// timed in alternating batches so that a slow spell of the machine hits both: run_continuum
/// called again in one process (what gouge.solve, a sweep or a fit pays per solve: scene to
/// column, solve, porosity profile, summary, its own CPU clock), and the cpu_seconds of
/// `gouge solve` in fresh processes (a first solve in its process each).
void command_line_rows(bool quick, double& check) {
  const Scene scene = parse_scene(command_line_scene, {}, "bench scene");
  const Column c = bench_column(256);
  SteadyOutputs core;
  core.porosity = core.branches = false;
  const double V_core = solve_steady_stress(c, 0.30, ModelSpec{}, nullptr, core).wall_velocity;
  const double V_scene = run_continuum(scene, std::nullopt, false).profile.wall_velocity;
  std::vector<double> cores, warms, ratios;
  for (int r = 0; r < (quick ? 3 : 21); ++r) {
    cores.push_back(
        median_seconds([&] { check += solve_steady_stress(c, 0.30, ModelSpec{}, nullptr, core).wall_velocity; }, 1));
    warms.push_back(median_seconds([&] { check += run_continuum(scene, std::nullopt, false).cpu_seconds; }, 1));
    ratios.push_back(warms.back() / cores.back());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double core_seconds = median(cores);
  std::vector<double> fresh = fresh_process_cpu_seconds(quick ? 3 : 7);
  std::sort(fresh.begin(), fresh.end());
  std::printf("\ncommand line's path, steady SBC at 256 cells, against the core solve ('gouge s' above)\n");
  std::printf("%-62s %10s %9s\n", "", "CPU s", "/ core");
  std::printf("%-62s %10.3e %9.2f\n", "core solve (alternating with the next row)", core_seconds, 1.0);
  std::printf("%-62s %10.3e %9.2f   (median of %zu paired ratios)\n", "run_continuum, called again in one process",
              median(warms), median(ratios), ratios.size());
  if (fresh.empty()) {
    std::printf("%-62s %10s\n", "gouge solve in a fresh process (its cpu_seconds)", "failed");
  } else {
    const std::string label =
        "gouge solve in a fresh process (its cpu_seconds), median of " + std::to_string(fresh.size());
    const double m = fresh[fresh.size() / 2];
    std::printf("%-62s %10.3e %9.2f   (%.3e .. %.3e)\n", label.c_str(), m, m / core_seconds, fresh.front(),
                fresh.back());
  }
  // The per-cell power of the porosity profile (Eq. 8 over 256 cells of the solve's I), by
  // pow_each and by std::pow, side by side.
  const SteadyProfile profile = solve_steady_stress(c, 0.30, ModelSpec{});
  std::vector<double> inertial(profile.shear_rate.size()), power(inertial.size());
  for (std::size_t j = 0; j < inertial.size(); ++j)
    inertial[j] = inertial_number_of(std::abs(profile.shear_rate[j]), c.normal_stress);
  const double b = c.law.dilatancy.b;
  const double t_each = median_seconds([&] { pow_each(inertial.data(), b, power.data(), inertial.size()); }, 11);
  check += power[7];
  const double t_std = median_seconds(
      [&] {
        for (std::size_t j = 0; j < inertial.size(); ++j) power[j] = std::pow(inertial[j], b);
      },
      11);
  check += power[7];
  std::printf("%-62s %10.3e %9.2f   (std::pow %.3e: %.1fx; %s)\n", "of which I^b over the 256 cells (pow_each)", t_each,
              t_each / core_seconds, t_std, t_std / t_each,
              vector_pow_available() ? "vector exp2 and log2" : "std::pow on this CPU/build");
  cold_path_rows(scene, core_seconds, check);
  if (std::abs(V_scene - V_core) > 1e-12 * V_core)
    std::printf("(the scene's V %.12g differs from the core problem's %.12g)\n", V_scene, V_core);
}

/// What SciPy's side computes (fluidity, shear rate, velocity): the 'gouge s' columns. The
/// '+outputs' columns add the porosity profile (and for RBC the closed-form branch scan), as the
/// command line does.
SteadyOutputs core_outputs() {
  SteadyOutputs core;
  core.porosity = core.branches = false;
  return core;
}

/// Steady SBC at mu = 0.30 against the closed form V(mu), per grid, beside SciPy and a plain
/// Newton-Thomas loop.
void sbc_rows(const BenchOptions& o, const std::vector<int>& grids, const std::vector<ScipyRow>& scipy, double& check) {
  const double V_exact = analytic_wall_velocity(bench_column(16), 0.30);
  const SteadyOutputs core = core_outputs();
  std::printf(
      "steady SBC, mu = 0.30: error of V against the closed form (CPU seconds per solve; 'plain': a\n"
      "hand-written Newton with a Thomas elimination on the same rows, in this binary)\n");
  std::printf("%8s %12s %12s %9s %12s %9s %12s %12s %12s %10s\n", "cells", "gouge err", "gouge s", "ns/cell",
              "+outputs s", "plain ns", "plain err", "SciPy err", "SciPy s", "ratio");
  std::vector<double> plain_g, plain_work;
  for (int cells : grids) {
    const Column c = bench_column(cells);
    SteadyProfile p;
    const double t =
        median_seconds([&] { p = solve_steady_stress(c, 0.30, ModelSpec{}, nullptr, core); }, o.quick ? 5 : 21);
    const double t_all = median_seconds([&] { check += solve_steady_stress(c, 0.30, ModelSpec{}).friction; }, 5);
    double V_plain = 0.0;
    const double t_plain =
        median_seconds([&] { V_plain = plain_newton_thomas_sbc(c, 0.30, plain_g, plain_work); }, o.quick ? 5 : 21);
    check += p.wall_velocity + V_plain;
    std::printf("%8d %12.3e %12.3e %9.1f %12.3e %9.1f %12.3e", cells, std::abs(p.wall_velocity - V_exact) / V_exact, t,
                1e9 * t / cells, t_all, 1e9 * t_plain / cells, std::abs(V_plain - V_exact) / V_exact);
    const ScipyRow* r = find_row(scipy, "sbc", cells);
    if (r && !r->answers.empty()) {
      std::printf(" %12.3e %12.3e", std::abs(r->answers[0] - V_exact) / V_exact, r->seconds);
      print_ratio(r->seconds, t);
    } else {
      std::printf(" %12s %12s %10s\n", "not run", "not run", "n/a");
    }
  }
}

/// Steady RBC at V = 1e-2 (mu unknown) against the closed-form root, per grid, beside SciPy.
void rbc_rows(const BenchOptions& o, const std::vector<int>& grids, const std::vector<ScipyRow>& scipy, double& check) {
  const SteadyOutputs core = core_outputs();
  const std::vector<double> roots = analytic_branches(bench_column(16), 1e-2, 1.0);
  const double mu_exact = roots.empty() ? NAN : roots.back();
  std::printf("\nsteady RBC, V = 1e-2 (mu unknown): error of mu against the closed-form root %.12f (CPU s)\n",
              mu_exact);
  std::printf("%8s %12s %12s %9s %12s %12s %12s %10s %14s\n", "cells", "gouge err", "gouge s", "ns/cell", "+outputs s",
              "SciPy err", "SciPy s", "ratio", "band+DQ-Jac s");
  for (int cells : grids) {
    const Column c = bench_column(cells);
    SteadyProfile p;
    ModelSpec dq;
    dq.exact_jacobian = false;  // SUNDIALS's band solver on the interleaved form, difference quotients
    const double t = median_seconds([&] { p = solve_steady_rate(c, 1e-2, ModelSpec{}, core); }, o.quick ? 5 : 21);
    const double t_all = median_seconds([&] { check += solve_steady_rate(c, 1e-2, ModelSpec{}).friction; }, 5);
    const double t_dq = median_seconds([&] { check += solve_steady_rate(c, 1e-2, dq, core).friction; }, 5);
    check += p.friction;
    std::printf("%8d %12.3e %12.3e %9.1f %12.3e", cells, std::abs(p.friction - mu_exact) / mu_exact, t, 1e9 * t / cells,
                t_all);
    const ScipyRow* r = find_row(scipy, "rbc", cells);
    if (r && !r->answers.empty()) {
      std::printf(" %12.3e %12.3e", std::abs(r->answers[0] - mu_exact) / mu_exact, r->seconds);
      std::printf(" %10.1f %14.3e\n", r->seconds / t, t_dq);
    } else {
      std::printf(" %12s %12s %10s %14.3e\n", "not run", "not run", "n/a", t_dq);
    }
  }
}

/// Start-up from rest (momentum, fluidity, porosity), 256 cells, to t = 1000 inertial times:
/// error of the top friction at t = 1, 10, 100, 1000 against gouge at rtol 1e-10, per tolerance.
void startup_rows(const BenchOptions& o, const std::vector<ScipyRow>& scipy, double& check) {
  const bool have_scipy = !scipy.empty();
  const Column c = bench_column(256);
  const double t_inertial = std::sqrt(units::grain_density / c.normal_stress);
  TransientOptions startup;
  startup.wall_velocity = 1e-2;
  startup.max_time = 1000.0 * t_inertial;
  ModelSpec tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-13;
  const std::vector<double> reference = startup_frictions(solve_transient(c, tight, startup), t_inertial);
  std::vector<std::pair<double, double>> scipy_points;
  for (const auto& r : scipy)
    if (r.problem == "startup") scipy_points.emplace_back(worst_relative(r.answers, reference), r.seconds);
  std::printf("\nstart-up from rest to t = 1000 t_i (momentum + fluidity + porosity), 256 cells: worst relative\n");
  std::printf("error of the top friction at t = 1, 10, 100, 1000 t_i against gouge at rtol 1e-10\n");
  std::printf("%8s %12s %12s %14s %10s %14s\n", "rtol", "gouge err", "gouge s", "SciPy s @err", "ratio",
              "gouge DQ-Jac s");
  const std::vector<double> tolerances =
      o.quick ? std::vector<double>{1e-3, 1e-5} : std::vector<double>{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  for (double rtol : tolerances) {
    ModelSpec spec, dq;
    spec.relative_tolerance = dq.relative_tolerance = rtol;
    spec.absolute_tolerance = dq.absolute_tolerance = 0.1 * rtol;  // as the defaults (1e-6, 1e-7)
    dq.exact_jacobian = false;
    TransientResult r;
    const double t = median_seconds([&] { r = solve_transient(c, spec, startup); }, o.quick ? 1 : 3);
    const double t_dq = median_seconds([&] { check += solve_transient(c, dq, startup).steps; }, o.quick ? 1 : 3);
    const double error = worst_relative(startup_frictions(r, t_inertial), reference);
    const double t_scipy = time_at_error(scipy_points, error);
    std::printf("%8.0e %12.3e %12.3e", rtol, error, t);
    if (std::isfinite(t_scipy))
      std::printf(" %14.3e %10.1f %14.3e\n", t_scipy, t_scipy / t, t_dq);
    else
      std::printf(" %14s %10s %14.3e\n", have_scipy ? "outside range" : "not run", "n/a", t_dq);
  }
  if (have_scipy) {
    std::printf("SciPy solve_ivp BDF points (rtol: error, s):");
    for (const auto& r : scipy)
      if (r.problem == "startup")
        std::printf("  %.0e: %.3e, %.3e", r.setting, worst_relative(r.answers, reference), r.seconds);
    std::printf("\n");
  }
}

/// The targets, at the defaults (256 cells).
void target_rows(const BenchOptions& o, const std::vector<ScipyRow>& scipy, double& check) {
  const Column c = bench_column(256);
  TransientOptions full;
  full.wall_velocity = 1e-2;
  const double startup_full =
      median_seconds([&] { check += solve_transient(c, ModelSpec{}, full).steps; }, o.quick ? 1 : 5);
  const int points = o.quick ? 1000 : 10000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < points; ++k)
    check += solve_steady_stress(c, 0.262 + (0.40 - 0.262) * k / (points - 1), ModelSpec{}).friction;
  const double sweep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e4 / points;
  Column far = c;  // a dirichlet g_w far from g_loc (g_loc(0.30) = 1.1e-3)
  far.bottom.fluidity = far.top.fluidity = 0.1;
  const double sbc_far = median_seconds([&] { check += solve_steady_stress(far, 0.30, ModelSpec{}).friction; }, 51);
  const double sbc = median_seconds([&] { check += solve_steady_stress(c, 0.30, ModelSpec{}).friction; }, 51);
  const double rbc = median_seconds([&] { check += solve_steady_rate(c, 1e-2, ModelSpec{}).friction; }, 21);
  double scipy_sweep = NAN;
  for (const auto& r : scipy)
    if (r.problem == "sweep") scipy_sweep = r.seconds;
  std::printf("\ntargets (256 cells, default tolerances)         gouge s     target\n");
  std::printf("full start-up, rest to strain 20               %10.3e   2.0e-02\n", startup_full);
  std::printf("steady SBC, g_w = 1e-4                         %10.3e   1.0e-04\n", sbc);
  std::printf("steady SBC, g_w = 0.1 (far from g_loc)         %10.3e   1.0e-04\n", sbc_far);
  std::printf("steady RBC, V = 1e-2                           %10.3e   5.0e-04\n", rbc);
  std::printf("1e4-point SBC sweep                            %10.3e   1.0e+00", sweep);
  if (std::isfinite(scipy_sweep)) std::printf("   (SciPy %.3e, ratio %.1f)", scipy_sweep, scipy_sweep / sweep);
  std::printf("\n");
  if (scipy.empty() && !o.skip_reference)
    std::printf("(SciPy not run: needs /usr/bin/python3 with python3-scipy, from the repository root)\n");
}

int run_continuum_bench(const BenchOptions& o) {
  const auto scipy = o.skip_reference ? std::vector<ScipyRow>{} : scipy_rows(o.quick);
  const std::vector<int> grids =
      o.quick ? std::vector<int>{16, 64, 256} : std::vector<int>{16, 32, 64, 128, 256, 512, 1024};
  double check = 0;  // keeps the optimiser from dropping the work
  std::printf("gouge bench continuum: KK-NGF, Eq. 5, N = 1e-4, H = 96, A = 0.7, dirichlet g_w = 1e-4\n");
  std::printf("(median seconds per solve; errors by gouge for both codes; ratio = SciPy / gouge at that error)\n\n");
  sbc_rows(o, grids, scipy, check);
  rbc_rows(o, grids, scipy, check);
  startup_rows(o, scipy, check);
  target_rows(o, scipy, check);
  command_line_rows(o.quick, check);
  if (check == 0.12345) std::printf("\n");
  return 0;
}

}  // namespace gouge

namespace gouge {

/// RMS over 64 evenly spaced heights of the difference of two profiles v(y)/V (cell centres,
/// linear between them, the wall values 0 and V beyond the first and last centres).
double profile_rms(const continuum::SteadyProfile& a, const continuum::SteadyProfile& b) {
  auto at = [](const continuum::SteadyProfile& p, double s) {
    const double y = s * p.thickness;
    if (y <= p.y.front()) return p.velocity.front() * y / p.y.front() / p.wall_velocity;
    if (y >= p.y.back())
      return (p.velocity.back() +
              (p.wall_velocity - p.velocity.back()) * (y - p.y.back()) / (p.thickness - p.y.back())) /
             p.wall_velocity;
    const auto k = static_cast<std::size_t>(std::upper_bound(p.y.begin(), p.y.end(), y) - p.y.begin());
    const double w = (y - p.y[k - 1]) / (p.y[k] - p.y[k - 1]);
    return (p.velocity[k - 1] + w * (p.velocity[k] - p.velocity[k - 1])) / p.wall_velocity;
  };
  double sum = 0;
  for (int k = 0; k < 64; ++k) {
    const double s = (k + 0.5) / 64.0, d = at(a, s) - at(b, s);
    sum += d * d;
  }
  return std::sqrt(sum / 64.0);
}

// Work-precision of the steady continuum solve for two questions: mu at the given I (relative
// error) and the velocity profile (RMS of v/V), of a steady RBC solve (I = 2e-2, H = 24,
// N = 1e-4, dirichlet g_w = 1e-4) against a 4096-cell reference with a tight Newton tolerance,
// over grid sizes and residual tolerances, with the CPU time per solve.
int run_precision_bench(const BenchOptions& o) {
  using namespace continuum;
  Column c;
  c.law = local_law(Laws{}, ModelSpec{});
  c.normal_stress = 1e-4;
  c.thickness = 24.0;
  c.bottom.fluidity = c.top.fluidity = 1e-4;
  const double V = 2e-2 * c.thickness * std::sqrt(c.normal_stress / units::grain_density);
  ModelSpec tight;
  tight.residual_tolerance = 1e-13;
  c.cells = 4096;
  const SteadyProfile reference_profile = solve_steady_rate(c, V, tight);
  const double reference = reference_profile.friction;
  std::FILE* csv = o.output.empty() ? nullptr : std::fopen(o.output.c_str(), "w");
  if (!o.output.empty() && !csv) throw std::invalid_argument("--output " + o.output + ": cannot be written");
  if (csv) std::fprintf(csv, "cells,residual_tolerance,relative_error,profile_rms_error,cpu_seconds\n");
  std::printf("gouge bench precision: steady RBC mu at I = 2e-2, H = 24; reference %.10f (4096 cells)\n", reference);
  std::printf("%8s %12s %14s %14s %12s\n", "cells", "tolerance", "rel. error", "profile RMS", "seconds");
  for (int cells : {8, 16, 32, 64, 128, 256, 512, 1024})
    for (double tol : {1e-4, 1e-7, 1e-10}) {
      c.cells = cells;
      ModelSpec spec;
      spec.residual_tolerance = tol;
      SteadyProfile profile;
      const double seconds = median_seconds([&] { profile = solve_steady_rate(c, V, spec); }, o.quick ? 3 : 11);
      const double error = std::abs(profile.friction - reference) / reference;
      const double rms = profile_rms(profile, reference_profile);
      std::printf("%8d %12.0e %14.3e %14.3e %12.3e\n", cells, tol, error, rms, seconds);
      if (csv) std::fprintf(csv, "%d,%g,%.6e,%.6e,%.6e\n", cells, tol, error, rms, seconds);
    }
  if (csv) std::fclose(csv);
  return 0;
}

}  // namespace gouge

namespace gouge {

// Stability map: which continuum method succeeds, fails to converge, or gives grid-dependent
// answers, over the inertial number (hence H/xi) and the grid. RBC at H = 48, N = 1e-4, g = 0
// walls; for each model and I the steady solve runs on 32, 128 and 512 cells (KINSOL), and for
// the localizing law also the transient (IDA) with A = 0 ("local") and with NGF. An answer is
// grid-dependent when mu or the band fraction moves by more than 1% (0.05) from 128 to 512
// cells, or when a band's edge (10%-90% of its peak rate) shrinks by half or more with the grid.
// With --quick the transients skip 512 cells: their rows compare 32 with 128 cells instead,
// say so in the outcome, and leave the 512-cell columns "not run".
int run_stability_map(const BenchOptions& o) {
  using namespace continuum;
  const Laws laws;
  const double H = 48.0, N = 1e-4;
  std::FILE* csv = o.output.empty() ? nullptr : std::fopen(o.output.c_str(), "w");
  if (!o.output.empty() && !csv) throw std::invalid_argument("--output " + o.output + ": cannot be written");
  if (csv) std::fprintf(csv, "method,inertial_number,h_over_xi,outcome,mu_512,band_fraction_512\n");
  std::printf("gouge bench stability: RBC, H = %.0f, N = %g, g = 0 walls; outcome over 32/128/512 cells\n", H, N);
  std::printf("%-26s %10s %8s %22s %10s %10s\n", "method", "I", "H/xi", "outcome", "mu(512)", "band(512)");
  struct Method {
    const char* name;
    ModelKind kind;
    bool transient;
    bool nonlocal;
  };
  const Method methods[] = {{"local mu(I) steady", ModelKind::local, false, false},
                            {"ngf steady", ModelKind::ngf, false, true},
                            {"localizing ngf steady", ModelKind::localizing, false, true},
                            {"localizing A=0 transient", ModelKind::localizing, true, false},
                            {"localizing ngf transient", ModelKind::localizing, true, true}};
  for (const auto& m : methods)
    for (double I : {1e-3, 3e-3, 1e-2, 3e-2}) {
      ModelSpec spec;
      spec.kind = m.kind;
      spec.end_strain = 10.0;
      const double V = I * H * std::sqrt(N / units::grain_density);
      double mu[3] = {0, 0, 0}, band[3] = {0, 0, 0}, edge[3] = {0, 0, 0};
      bool failed = false;
      const int grids[3] = {32, 128, 512};
      const int finest = m.transient && o.quick ? 1 : 2;  // index of the finest grid run
      for (int k = 0; k <= finest && !failed; ++k) {
        spec.cells = grids[k];
        Column c = make_column(laws, spec, N, H);
        c.bottom.fluidity = c.top.fluidity = 0.0;
        if (!m.nonlocal) c.kind = ModelKind::local;
        SteadyProfile p;
        if (m.transient) {
          TransientOptions t;
          t.wall_velocity = V;
          t.dilatancy = false;
          t.initial_fluidity = 1e-4;
          const TransientResult r = solve_transient(c, spec, t);
          failed = r.state == TransientState::failed;
          p = r.final_profile;
        } else {
          p = solve_steady_rate(c, V, spec);
          failed = p.status != SolveStatus::converged;
        }
        mu[k] = p.friction;
        band[k] = band_fraction(p.shear_rate, V / H);
        edge[k] = band_edge_width(p.y, p.shear_rate);
      }
      const double mu_xi = local_friction(local_law(laws, spec), I);
      const double xi =
          cooperativity_length(spec.nonlocal_amplitude, mu_xi, laws.friction.mu_qs, spec.nonlocal_exponent);
      std::string outcome = "converged";
      const int f = finest, c = finest - 1;  // finest grid against the one below it
      if (failed)
        outcome = "failed";
      else if (std::abs(mu[f] - mu[c]) > 0.01 * mu[f] || std::abs(band[f] - band[c]) > 0.05 ||
               (band[f] < 0.5 && edge[c] > 0 && edge[f] < 0.5 * edge[c]))
        outcome = "grid-dependent";  // a band whose edge shrinks with the cells has no length of its own
      if (finest < 2) outcome += " (32->128)";
      char mu_text[32] = "not run", band_text[32] = "not run";
      if (finest == 2 && !failed) {
        std::snprintf(mu_text, sizeof mu_text, "%.6g", mu[2]);
        std::snprintf(band_text, sizeof band_text, "%.4g", band[2]);
      }
      std::printf("%-26s %10.0e %8.2f %22s %10s %10s\n", m.name, I, H / xi, outcome.c_str(), mu_text, band_text);
      if (csv) std::fprintf(csv, "%s,%g,%.4g,%s,%s,%s\n", m.name, I, H / xi, outcome.c_str(), mu_text, band_text);
    }
  if (csv) std::fclose(csv);
  return 0;
}

}  // namespace gouge

namespace gouge {

// The sweep bench/python_sweep.py times from Python: steady SBC, H = 96, N = 1e-4, default
// model (KK-NGF, 256 cells, dirichlet g_w = 1e-4), stress ratio over [0.262, 0.40].
int run_sweep_bench(const BenchOptions& o) {
  const SceneTemplate scene("[layer]\nthickness = 96\n[loading]\nmode = \"stress\"\nnormal_stress = 1e-4\n",
                            "bench sweep scene");
  const int points = o.quick ? 1000 : 10000;
  SweepAxis axis{"loading.stress_ratio", {}};
  char value[32];
  for (int k = 0; k < points; ++k) {
    std::snprintf(value, sizeof value, "%.17g", 0.262 + (0.40 - 0.262) * k / (points - 1));
    axis.values.emplace_back(value);
  }
  std::printf("gouge bench sweep: %d steady SBC points (H = 96, N = 1e-4, KK-NGF, 256 cells)\n", points);
  for (int threads : {1, 0}) {
    const auto t0 = std::chrono::steady_clock::now();
    const ContinuumSweep r = sweep_continuum(scene, {axis}, std::nullopt, threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t steady = 0;
    for (const auto& s : r.state) steady += s == "steady";
    std::printf("threads %s: %.4f s (%.2f us per point), %zu of %d steady\n", threads ? "1" : "all", seconds,
                1e6 * seconds / points, steady, points);
  }
  return 0;
}

}  // namespace gouge
