#include "coupling/cli/solve_command.hpp"

#include <cstdio>
#include <optional>

#include "coupling/io/scene_file.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/continuum_run.hpp"

namespace gouge {

int run_solve(const SolveOptions& o) {
  Scene scene = load_scene(o.scene_path, o.overrides);
  if (!o.laws.empty()) apply_fit_file(scene, o.laws);
  std::optional<continuum::ModelKind> kind;
  if (!o.model.empty()) kind = continuum::model_kind_named(o.model, "--model");
  if (!o.quiet)
    std::fprintf(stderr, "gouge %s  solve %s -> %s\n", version().c_str(), o.scene_path.c_str(), o.output.c_str());
  const ContinuumRun run = run_continuum(scene, kind, o.transient);
  if (!o.quiet && run.reason != "requested") std::fprintf(stderr, "model auto: %s\n", run.reason.c_str());
  if (run.state == "failed") {
    std::fprintf(stderr, "gouge solve: %s\n", run.profile.message.c_str());
    return 1;
  }
  write_continuum_result(o.output, to_toml(scene), run);
  std::printf(
      "solve %s: model=%s state=%s I=%.4g mu=%.4f V=%.4g phi=%.5f I_c=%.4g regime=%s band_fraction=%.3f cpu=%.3gs\n",
      o.output.c_str(), continuum::to_string(run.model), run.state.c_str(), run.profile.inertial_number,
      run.profile.friction, run.profile.wall_velocity, run.porosity, run.critical_inertial_number, run.regime.c_str(),
      run.band_fraction, run.cpu_seconds);
  return 0;
}

}  // namespace gouge
