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
  for (int k = 0; k < points; ++k)
    check += solve_steady_stress(c, 0.262 + (0.40 - 0.262) * k / (points - 1), spec).friction;
  const double sweep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e4 / points;

  const auto ref = o.skip_reference ? std::map<std::string, double>{} : scipy_figures(o.quick);
  std::printf("gouge bench continuum: KK-NGF, Eq. 5, N=1e-4, H=96, A=0.7, g_w=1e-4, 256 cells (median s per solve)\n");
  std::printf("%-44s %12s %12s %10s %10s\n", "problem", "gouge", "SciPy", "speed-up", "target");
  auto row = [&](const char* name, const char* key, double ours, const char* target) {
    const auto it = ref.find(key);
    if (it != ref.end())
      std::printf("%-44s %12.3e %12.3e %10.1f %10s\n", name, ours, it->second, it->second / ours, target);
    else
      std::printf("%-44s %12.3e %12s %10s %10s\n", name, ours, "n/a", "n/a", target);
  };
  row("steady SBC (mu = 0.30)", "sbc", sbc, "2e-4 s");
  row("steady RBC (V = 1e-2, mu unknown)", "rbc", rbc, "1e-3 s");
  row("fluidity start-up alone (SBC, quasistatic)", "startup", startup_alone, "-");
  row("full start-up (momentum+fluidity+porosity)", "startup", startup_full, "2e-2 s");
  row("1e4-point SBC sweep", "sweep", sweep, "2 s");
  if (ref.empty() && !o.skip_reference)
    std::printf("(SciPy baseline not run: needs /usr/bin/python3 with python3-scipy, from the repository root)\n");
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
