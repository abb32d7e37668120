// Continuum timings beside the SciPy baseline (bench/continuum_scipy.py) on the same problems:
// Kamrin-Koval NGF, Eq. 5, N = 1e-4, H = 96, A = 0.7, dirichlet g_w = 1e-4, 256 cells.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/steady_solver.hpp"
#include "continuum/transient_solver.hpp"
#include "coupling/bench.hpp"

namespace gouge {

namespace {

using namespace continuum;

template <class F>
double median_seconds(F&& f, int repeat) {
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::map<std::string, double> scipy_figures(bool quick) {
  std::map<std::string, double> out;
  const std::string script = std::string(GOUGE_SOURCE_DIR) + "/bench/continuum_scipy.py";
  if (std::system("/usr/bin/python3 -c 'import scipy' > /dev/null 2>&1") != 0) return out;
  const std::string cmd = "/usr/bin/python3 " + script + (quick ? " --quick" : "");
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return out;
  char name[64];
  double value;
  while (std::fscanf(pipe.get(), "%63s %lf", name, &value) == 2) out[name] = value;
  return out;
}

}  // namespace

int run_continuum_bench(const BenchOptions& o) {
  Column c;
  c.law = local_law(Laws{}, ModelSpec{});
  c.normal_stress = 1e-4;
  c.thickness = 96.0;
  c.cells = 256;
  c.bottom.fluidity = c.top.fluidity = 1e-4;
  ModelSpec spec;
  const int repeat = o.quick ? 5 : 51;
  double check = 0;  // keeps the optimiser from dropping the work
  const double sbc = median_seconds([&] { check += solve_steady_stress(c, 0.30, spec).wall_velocity; }, repeat);
  const double rbc = median_seconds([&] { check += solve_steady_rate(c, 1e-2, spec).friction; }, repeat);
  // Full start-up: momentum, fluidity and porosity from rest to steady state (RBC, V = 1e-2).
  TransientOptions full;
  full.wall_velocity = 1e-2;
  const double startup_full = median_seconds([&] { check += solve_transient(c, spec, full).steps; }, o.quick ? 1 : 5);
  // Fluidity start-up alone (quasistatic momentum, SBC mu = 0.30), SciPy's solve_ivp problem.
  TransientOptions alone;
  alone.drive = Drive::stress;
  alone.shear_stress = 0.30 * c.normal_stress;
  alone.inertia = false;
  alone.dilatancy = false;
  const double startup_alone = median_seconds([&] { check += solve_transient(c, spec, alone).steps; }, o.quick ? 1 : 5);
  // 1e4 SBC points over mu in [0.262, 0.40] (each from scratch, as a sweep would).
  const int points = o.quick ? 1000 : 10000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < points; ++k) check += solve_steady_stress(c, 0.262 + (0.40 - 0.262) * k / (points - 1), spec).friction;
  const double sweep =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e4 / points;

  const auto ref = o.skip_reference ? std::map<std::string, double>{} : scipy_figures(o.quick);
  std::printf("gouge bench continuum: KK-NGF, Eq. 5, N=1e-4, H=96, A=0.7, g_w=1e-4, 256 cells (median s per solve)\n");
  std::printf("%-44s %12s %12s %10s %10s\n", "problem", "gouge", "SciPy", "speed-up", "target");
  auto row = [&](const char* name, const char* key, double ours, const char* target) {
    const auto it = ref.find(key);
    if (it != ref.end()) std::printf("%-44s %12.3e %12.3e %10.1f %10s\n", name, ours, it->second, it->second / ours, target);
    else std::printf("%-44s %12.3e %12s %10s %10s\n", name, ours, "n/a", "n/a", target);
  };
  row("steady SBC (mu = 0.30)", "sbc", sbc, "2e-4 s");
  row("steady RBC (V = 1e-2, mu unknown)", "rbc", rbc, "1e-3 s");
  row("fluidity start-up alone (SBC, quasistatic)", "startup", startup_alone, "-");
  row("full start-up (momentum+fluidity+porosity)", "startup", startup_full, "2e-2 s");
  row("1e4-point SBC sweep", "sweep", sweep, "2 s");
  if (ref.empty() && !o.skip_reference) std::printf("(SciPy baseline not run: needs /usr/bin/python3 with python3-scipy, from the repository root)\n");
  if (check == 0.12345) std::printf("\n");
  return 0;
}

}  // namespace gouge
