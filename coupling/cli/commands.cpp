#include "coupling/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "common/units.hpp"
#include "coupling/bench/bench.hpp"
#include "coupling/cli/compare_command.hpp"
#include "coupling/cli/dem_command.hpp"
#include "coupling/cli/fit_command.hpp"
#include "coupling/cli/judge_command.hpp"
#include "coupling/cli/sweep_command.hpp"
#include "coupling/io/data_files.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/continuum_run.hpp"

namespace gouge {

int run_command_line(int argc, char** argv) {
  CLI::App app{"gouge: rheology of sheared granular layers (DEM, continuum, coupling)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version());

  DemOptions dem;
  auto* dem_cmd = app.add_subcommand("dem", "run a 2D DEM shear simulation");
  dem_cmd->add_option("scene", dem.scene_path, "scene file (TOML)")->required();
  dem_cmd->add_option("-o,--output", dem.output, "result file (HDF5)")->capture_default_str();
  dem_cmd->add_option("--set", dem.overrides, "override a scene key: key=value (repeatable)");
  dem_cmd
      ->add_option_function<std::string>(
          "--threads",
          [&dem](const std::string& value) {
            if (value == "auto") {
              dem.threads = 0;
              return;
            }
            std::size_t used = 0;
            int n = 0;
            try {
              n = std::stoi(value, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used != value.size() || n < 1 || n > 256)
              throw std::invalid_argument("--threads = " + value + ": allowed range [1, 256] or auto");
            dem.threads = n;
          },
          "OpenMP threads, or auto (the faster count from a short trial, said in the run's header)")
      ->default_str("1");
  dem_cmd
      ->add_option("--kernel", dem.kernel,
                   "contact kernel: auto (avx512 where the CPU has it), scalar or avx512; all give bitwise the "
                   "same result")
      ->capture_default_str();
  dem_cmd->add_flag("--resume", dem.resume, "continue from OUTPUT.ckpt if present");
  dem_cmd->add_flag("--quiet", dem.quiet, "no progress on stderr");
  dem_cmd->add_option("--cache", dem.cache_dir, "folder of prepared samples");
  dem_cmd->add_option("--engine", dem.engine, "gouge (built in) or lammps (the same scene run by LAMMPS' lmp)")
      ->capture_default_str();
  dem_cmd->add_option("--ranks", dem.ranks, "--engine lammps: MPI ranks (mpirun -n K)")->capture_default_str();
  dem_cmd->add_flag("--keep-dumps", dem.keep_dumps, "--engine lammps: keep every frame's dump files");

  std::string solve_scene, solve_output = "solve.h5", solve_model, solve_laws;
  std::vector<std::string> solve_sets;
  bool solve_transient = false, solve_quiet = false;
  auto* solve_cmd = app.add_subcommand("solve", "solve the 1D continuum problem of a scene");
  solve_cmd->add_option("scene", solve_scene, "scene file (TOML)")->required();
  solve_cmd->add_option("-o,--output", solve_output, "result file (HDF5)")->capture_default_str();
  solve_cmd->add_option("--set", solve_sets, "override a scene key: key=value (repeatable)");
  solve_cmd
      ->add_option("--model", solve_model,
                   "local | ngf | localizing | auto (default: [model] kind). localizing: a rate-weakening "
                   "friction law on the equilibrium phi(I) (Eq. 8), NGF-regularised: bands below I_c, none above; "
                   "no evolving porosity, friction up to 13% above Eq. 5 below I_c (docs/continuum.md)")
      ->check(CLI::IsMember({"local", "ngf", "localizing", "auto"}));
  solve_cmd->add_option("--laws", solve_laws, "fit file (TOML) whose [laws] replace the scene's");
  solve_cmd->add_flag("--transient", solve_transient, "start-up from rest with IDA instead of the steady state");
  solve_cmd->add_flag("--quiet", solve_quiet, "no progress on stderr");

  FitOptions fit;
  auto* fit_cmd = app.add_subcommand("fit", "fit Eq. 5, Eq. 8 and c_N (Eq. 6) to DEM result files");
  fit_cmd->add_option("runs", fit.inputs, "DEM result files (HDF5)")->required();
  fit_cmd->add_option("-o,--output", fit.output, "fit file (TOML)")->capture_default_str();
  fit_cmd
      ->add_option("--model", fit.model,
                   "laws: Eq. 5, 8, c_N and the tails; ngf: the nonlocal model (A, each wall's fluidity ratio) "
                   "fitted to the runs' velocity profiles and mu or I (the shear rate compared)")
      ->capture_default_str();
  fit_cmd->add_flag("--include-transient", fit.include_transient,
                    "also fit runs that ended transient (counted in the fit file as runs_transient_included)");
  fit_cmd
      ->add_option("--bootstrap", fit.bootstrap,
                   "bootstrap resamples over replicate groups, beside the covariance intervals (0: none)")
      ->capture_default_str();
  fit_cmd
      ->add_option("--band-below", fit.band_inertial_limit,
                   "runs below this I give phi_c - phi_qs (Sect. 6); the rest are the control")
      ->capture_default_str();

  std::vector<std::string> judge_inputs;
  auto* judge_cmd = app.add_subcommand(
      "judge", "judge stored DEM results again by the current steady-state rule (rewrites each /summary)");
  judge_cmd->add_option("runs", judge_inputs, "DEM result files (HDF5)")->required();

  CompareOptions cmp;
  auto* compare_cmd = app.add_subcommand("compare", "a DEM result against the continuum on the same scene");
  compare_cmd->add_option("result", cmp.input, "result file (HDF5)")->required();
  compare_cmd->add_option("--laws", cmp.laws, "fit file (TOML)");
  compare_cmd->add_option("--set", cmp.overrides, "override a key of the stored scene (e.g. model.cells=512)");
  compare_cmd->add_option("-o,--output", cmp.output, "comparison file (HDF5)");
  compare_cmd->add_option("--model", cmp.model, "local | ngf | localizing | auto")
      ->check(CLI::IsMember({"local", "ngf", "localizing", "auto"}));

  std::vector<std::string> plot_inputs;
  std::string plot_dir = "figures", plot_laws;
  auto* plot_cmd = app.add_subcommand("plot", "PNG figures from result files (python3-matplotlib)");
  plot_cmd->add_option("results", plot_inputs, "result files (HDF5)")->required();
  plot_cmd->add_option("-o,--output", plot_dir, "folder for the PNGs")->capture_default_str();
  plot_cmd->add_option("--laws", plot_laws, "fit file to draw over the data");
  std::string plot_precision, plot_stability, plot_sweep, plot_compare;
  plot_cmd->add_option(
      "--compare", plot_compare,
      "comparison file of `gouge compare -o`: its DEM-continuum differences on the work-precision chart");
  plot_cmd->add_option("--sweep", plot_sweep, "table.csv of a continuum sweep over layer.thickness (SBC; cf. Fig. 8)");
  plot_cmd->add_option("--precision", plot_precision,
                       "CSV from `gouge bench precision --output` (work-precision chart)");
  plot_cmd->add_option("--stability", plot_stability, "CSV from `gouge bench stability --output` (stability map)");

  SweepOptions sweep;
  auto* sweep_cmd =
      app.add_subcommand("sweep", "many scenes as a grid over keys (continuum in-process, DEM as a campaign)");
  sweep_cmd->add_option("sweep", sweep.path, "sweep file (TOML)")->required();
  sweep_cmd->add_flag("--quiet", sweep.quiet, "no progress on stderr");
  sweep_cmd->add_flag("--mpi", sweep.mpi, "DEM scenes over the MPI ranks of this launch (run under mpirun)");

  BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "performance figures");
  bench_cmd->add_option("what", bench.what, "dem | continuum | precision | stability | sweep | fit")
      ->check(CLI::IsMember({"dem", "continuum", "precision", "stability", "sweep", "fit"}));
  bench_cmd->add_option("-o,--output", bench.output, "precision, stability: write the table as CSV");
  bench_cmd->add_flag("--quick", bench.quick, "fewer steps (a smoke run)");
  bench_cmd->add_flag("--no-reference", bench.skip_reference, "skip the LAMMPS / SciPy side-by-side run");

  auto* units_cmd = app.add_subcommand("units", "print the unit system and the paper's SI example (quartz)");

  // The common flags on every subcommand: --quiet everywhere; --threads and -o where they apply,
  // elsewhere refused with a hint instead of CLI11's "unknown option".
  bool quiet_unused = false;
  for (CLI::App* cmd : {fit_cmd, judge_cmd, compare_cmd, plot_cmd, bench_cmd, units_cmd})
    cmd->add_flag("--quiet", quiet_unused, "no progress on stderr (this command prints none; notes stay)");
  auto refuse = [](CLI::App* cmd, const std::string& flag, const std::string& hint) {
    cmd->add_option_function<std::string>(
           flag, [flag, hint](const std::string&) { throw std::invalid_argument(flag + ": " + hint); },
           "(not used here: " + hint + ")")
        ->group("");
  };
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
  if (*plot_cmd) {
    for (const auto& f : plot_inputs)
      if (!std::filesystem::exists(f)) throw std::invalid_argument(f + ": result file not found");
    std::string cmd = "/usr/bin/python3 '" + io::data_file("gouge_plot.py", "coupling/plot/gouge_plot.py") + "' -o '" +
                      plot_dir + "'";
    if (!plot_laws.empty()) cmd += " --laws '" + plot_laws + "'";
    if (!plot_precision.empty()) cmd += " --precision '" + plot_precision + "'";
    if (!plot_stability.empty()) cmd += " --stability '" + plot_stability + "'";
    if (!plot_sweep.empty()) cmd += " --sweep '" + plot_sweep + "'";
    if (!plot_compare.empty()) cmd += " --compare '" + plot_compare + "'";
    for (const auto& f : plot_inputs) cmd += " '" + f + "'";
    const int status = std::system(cmd.c_str());
    if (status != 0)
      throw std::runtime_error("plotting failed (needs /usr/bin/python3 with python3-matplotlib and python3-h5py)");
    return 0;
  }
  if (*solve_cmd) {
    Scene scene = load_scene(solve_scene, solve_sets);
    if (!solve_laws.empty()) apply_fit_file(scene, solve_laws);
    std::optional<continuum::ModelKind> kind;
    if (!solve_model.empty()) kind = continuum::model_kind_named(solve_model, "--model");
    if (!solve_quiet)
      std::fprintf(stderr, "gouge %s  solve %s -> %s\n", version().c_str(), solve_scene.c_str(), solve_output.c_str());
    const ContinuumRun run = run_continuum(scene, kind, solve_transient);
    if (!solve_quiet && run.reason != "requested") std::fprintf(stderr, "model auto: %s\n", run.reason.c_str());
    if (run.state == "failed") {
      std::fprintf(stderr, "gouge solve: %s\n", run.profile.message.c_str());
      return 1;
    }
    write_continuum_result(solve_output, to_toml(scene), run);
    std::printf(
        "solve %s: model=%s state=%s I=%.4g mu=%.4f V=%.4g phi=%.5f I_c=%.4g regime=%s band_fraction=%.3f cpu=%.3gs\n",
        solve_output.c_str(), continuum::to_string(run.model), run.state.c_str(), run.profile.inertial_number,
        run.profile.friction, run.profile.wall_velocity, run.porosity, run.critical_inertial_number, run.regime.c_str(),
        run.band_fraction, run.cpu_seconds);
    return 0;
  }
  if (*units_cmd) {
    const units::SiScales si;
    std::printf("gouge units (paper Sect. 3): length d, mass m, force kn*d; time t0 = sqrt(m/kn); rho = 4/pi\n");
    std::printf(
        "quartz example: d = %g m, E = %g Pa, rho = %g kg/m^3 -> t0 = %.4g s, velocity unit %.4g m/s, "
        "stress unit %.4g Pa\n",
        si.diameter_m, si.youngs_modulus_pa, si.density_kg_m3, si.time_s(), si.velocity_m_s(), si.stress_pa());
    return 0;
  }
  return 0;
}

}  // namespace gouge
