#include "coupling/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/units.hpp"
#include "coupling/bench/bench.hpp"
#include "coupling/cli/compare_command.hpp"
#include "coupling/cli/dem_command.hpp"
#include "coupling/cli/fit_command.hpp"
#include "coupling/cli/judge_command.hpp"
#include "coupling/cli/plot_command.hpp"
#include "coupling/cli/solve_command.hpp"
#include "coupling/cli/sweep_command.hpp"
#include "coupling/io/version.hpp"

namespace gouge {

namespace {

/// --threads: a count in [1, 256], or auto (0: the faster count from a short trial).
int thread_count(const std::string& value) {
  if (value == "auto") return 0;
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || n < 1 || n > 256)
    throw std::invalid_argument("--threads = " + value + ": allowed range [1, 256] or auto");
  return n;
}

CLI::App* add_dem(CLI::App& app, DemOptions& dem) {
  auto* cmd = app.add_subcommand("dem", "run a 2D DEM shear simulation");
  cmd->add_option("scene", dem.scene_path, "scene file (TOML)")->required();
  cmd->add_option("-o,--output", dem.output, "result file (HDF5)")->capture_default_str();
  cmd->add_option("--set", dem.overrides, "override a scene key: key=value (repeatable)");
  cmd->add_option_function<std::string>(
         "--threads", [&dem](const std::string& value) { dem.threads = thread_count(value); },
         "OpenMP threads, or auto (the faster count from a short trial, said in the run's header)")
      ->default_str("1");
  cmd->add_option("--kernel", dem.kernel,
                  "contact kernel: auto (avx512 where the CPU has it), scalar or avx512; all give bitwise the "
                  "same result")
      ->capture_default_str();
  cmd->add_flag("--resume", dem.resume, "continue from OUTPUT.ckpt if present");
  cmd->add_flag("--quiet", dem.quiet, "no progress on stderr");
  cmd->add_option("--cache", dem.cache_dir, "folder of prepared samples");
  cmd->add_option("--engine", dem.engine, "gouge (built in) or lammps (the same scene run by LAMMPS' lmp)")
      ->capture_default_str();
  cmd->add_option("--ranks", dem.ranks, "--engine lammps: MPI ranks (mpirun -n K)")->capture_default_str();
  cmd->add_flag("--keep-dumps", dem.keep_dumps, "--engine lammps: keep every frame's dump files");
  return cmd;
}

CLI::App* add_solve(CLI::App& app, SolveOptions& solve) {
  auto* cmd = app.add_subcommand("solve", "solve the 1D continuum problem of a scene");
  cmd->add_option("scene", solve.scene_path, "scene file (TOML)")->required();
  cmd->add_option("-o,--output", solve.output, "result file (HDF5)")->capture_default_str();
  cmd->add_option("--set", solve.overrides, "override a scene key: key=value (repeatable)");
  cmd->add_option("--model", solve.model,
                  "local | ngf | localizing | auto (default: [model] kind). localizing: a rate-weakening "
                  "friction law on the equilibrium phi(I) (Eq. 8), NGF-regularised: bands below I_c, none above; "
                  "no evolving porosity, friction up to 13% above Eq. 5 below I_c (docs/continuum.md)")
      ->check(CLI::IsMember({"local", "ngf", "localizing", "auto"}));
  cmd->add_option("--laws", solve.laws, "fit file (TOML) whose [laws] replace the scene's");
  cmd->add_flag("--transient", solve.transient, "start-up from rest with IDA instead of the steady state");
  cmd->add_flag("--quiet", solve.quiet, "no progress on stderr");
  return cmd;
}

CLI::App* add_fit(CLI::App& app, FitOptions& fit) {
  auto* cmd = app.add_subcommand("fit", "fit Eq. 5, Eq. 8 and c_N (Eq. 6) to DEM result files");
  cmd->add_option("runs", fit.inputs, "DEM result files (HDF5)")->required();
  cmd->add_option("-o,--output", fit.output, "fit file (TOML)")->capture_default_str();
  cmd->add_option("--model", fit.model,
                  "laws: Eq. 5, 8, c_N and the tails; ngf: the nonlocal model (A, each wall's fluidity ratio) "
                  "fitted to the runs' velocity profiles and mu or I (the shear rate compared)")
      ->capture_default_str();
  cmd->add_flag("--include-transient", fit.include_transient,
                "also fit runs that ended transient (counted in the fit file as runs_transient_included)");
  cmd->add_option("--bootstrap", fit.bootstrap,
                  "bootstrap resamples over replicate groups, beside the covariance intervals (0: none)")
      ->capture_default_str();
  cmd->add_option("--band-below", fit.band_inertial_limit,
                  "runs below this I give phi_c - phi_qs (Sect. 6); the rest are the control")
      ->capture_default_str();
  return cmd;
}

CLI::App* add_judge(CLI::App& app, std::vector<std::string>& inputs) {
  auto* cmd = app.add_subcommand(
      "judge", "judge stored DEM results again by the current steady-state rule (rewrites each /summary)");
  cmd->add_option("runs", inputs, "DEM result files (HDF5)")->required();
  return cmd;
}

CLI::App* add_compare(CLI::App& app, CompareOptions& cmp) {
  auto* cmd = app.add_subcommand("compare", "a DEM result against the continuum on the same scene");
  cmd->add_option("result", cmp.input, "result file (HDF5)")->required();
  cmd->add_option("--laws", cmp.laws, "fit file (TOML)");
  cmd->add_option("--set", cmp.overrides, "override a key of the stored scene (e.g. model.cells=512)");
  cmd->add_option("-o,--output", cmp.output, "comparison file (HDF5)");
  cmd->add_option("--model", cmp.model, "local | ngf | localizing | auto")
      ->check(CLI::IsMember({"local", "ngf", "localizing", "auto"}));
  return cmd;
}

CLI::App* add_plot(CLI::App& app, PlotOptions& plot) {
  auto* cmd = app.add_subcommand("plot", "PNG figures from result files (python3-matplotlib)");
  cmd->add_option("results", plot.inputs, "result files (HDF5)")->required();
  cmd->add_option("-o,--output", plot.folder, "folder for the PNGs")->capture_default_str();
  cmd->add_option("--laws", plot.laws, "fit file to draw over the data");
  cmd->add_option("--compare", plot.compare,
                  "comparison file of `gouge compare -o`: its DEM-continuum differences on the work-precision chart");
  cmd->add_option("--sweep", plot.sweep, "table.csv of a continuum sweep over layer.thickness (SBC; cf. Fig. 8)");
  cmd->add_option("--precision", plot.precision, "CSV from `gouge bench precision --output` (work-precision chart)");
  cmd->add_option("--stability", plot.stability, "CSV from `gouge bench stability --output` (stability map)");
  return cmd;
}

CLI::App* add_sweep(CLI::App& app, SweepOptions& sweep) {
  auto* cmd = app.add_subcommand("sweep", "many scenes as a grid over keys (continuum in-process, DEM as a campaign)");
  cmd->add_option("sweep", sweep.path, "sweep file (TOML)")->required();
  cmd->add_flag("--quiet", sweep.quiet, "no progress on stderr");
  cmd->add_flag("--mpi", sweep.mpi, "DEM scenes over the MPI ranks of this launch (run under mpirun)");
  return cmd;
}

CLI::App* add_bench(CLI::App& app, BenchOptions& bench) {
  auto* cmd = app.add_subcommand("bench", "performance figures");
  cmd->add_option("what", bench.what, "dem | continuum | precision | stability | sweep | fit")
      ->check(CLI::IsMember({"dem", "continuum", "precision", "stability", "sweep", "fit"}));
  cmd->add_option("-o,--output", bench.output, "precision, stability: write the table as CSV");
  cmd->add_flag("--quick", bench.quick, "fewer steps (a smoke run)");
  cmd->add_flag("--no-reference", bench.skip_reference, "skip the LAMMPS / SciPy side-by-side run");
  return cmd;
}

/// An option a command does not take, refused with a hint instead of CLI11's "unknown option".
void refuse(CLI::App* cmd, const std::string& flag, const std::string& hint) {
  cmd->add_option_function<std::string>(
         flag, [flag, hint](const std::string&) { throw std::invalid_argument(flag + ": " + hint); },
         "(not used here: " + hint + ")")
      ->group("");
}

int run_units() {
  const units::SiScales si;
  std::printf("gouge units (paper Sect. 3): length d, mass m, force kn*d; time t0 = sqrt(m/kn); rho = 4/pi\n");
  std::printf(
      "quartz example: d = %g m, E = %g Pa, rho = %g kg/m^3 -> t0 = %.4g s, velocity unit %.4g m/s, "
      "stress unit %.4g Pa\n",
      si.diameter_m, si.youngs_modulus_pa, si.density_kg_m3, si.time_s(), si.velocity_m_s(), si.stress_pa());
  return 0;
}

}  // namespace

int run_command_line(int argc, char** argv) {
  CLI::App app{"gouge: rheology of sheared granular layers (DEM, continuum, coupling)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version());

  DemOptions dem;
  SolveOptions solve;
  FitOptions fit;
  std::vector<std::string> judge_inputs;
  CompareOptions cmp;
  PlotOptions plot;
  SweepOptions sweep;
  BenchOptions bench;
  CLI::App* dem_cmd = add_dem(app, dem);
  CLI::App* solve_cmd = add_solve(app, solve);
  CLI::App* fit_cmd = add_fit(app, fit);
  CLI::App* judge_cmd = add_judge(app, judge_inputs);
  CLI::App* compare_cmd = add_compare(app, cmp);
  CLI::App* plot_cmd = add_plot(app, plot);
  CLI::App* sweep_cmd = add_sweep(app, sweep);
  CLI::App* bench_cmd = add_bench(app, bench);
  CLI::App* units_cmd = app.add_subcommand("units", "print the unit system and the paper's SI example (quartz)");

  // The common flags on every subcommand: --quiet everywhere; --threads and -o where they apply,
  // elsewhere refused with a hint.
  bool quiet_unused = false;
  for (CLI::App* cmd : {fit_cmd, judge_cmd, compare_cmd, plot_cmd, bench_cmd, units_cmd})
    cmd->add_flag("--quiet", quiet_unused, "no progress on stderr (this command prints none; notes stay)");
  for (CLI::App* cmd : {solve_cmd, fit_cmd, judge_cmd, compare_cmd, plot_cmd, bench_cmd, units_cmd})
    refuse(cmd, "--threads",
           std::string("gouge ") + cmd->get_name() +
               " runs on one thread; --threads applies to gouge dem (gouge sweep: `processes` in the sweep file)");
  refuse(sweep_cmd, "--threads", "a DEM sweep runs `processes` (sweep file) single-thread gouge dem processes");
  refuse(sweep_cmd, "-o,--output", "the sweep file's `output` key names the results folder");
  refuse(units_cmd, "-o,--output", "gouge units prints to stdout only");
  refuse(judge_cmd, "-o,--output", "gouge judge rewrites the /summary of each file it is given");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (*dem_cmd) return run_dem(dem);
  if (*bench_cmd) return run_bench(bench);
  if (*fit_cmd) return run_fit(fit);
  if (*judge_cmd) return run_judge(judge_inputs);
  if (*sweep_cmd) {
    sweep.self = std::filesystem::canonical("/proc/self/exe").string();
    return run_sweep(sweep);
  }
  if (*compare_cmd) return run_compare(cmp);
  if (*plot_cmd) return run_plot(plot);
  if (*solve_cmd) return run_solve(solve);
  if (*units_cmd) return run_units();
  return 0;
}

}  // namespace gouge
