#pragma once
// One continuum solve of a scene: the model (or `auto`'s choice), steady (KINSOL) or
// transient (IDA), and the summary quantities of the result-file contract.
#include <optional>
#include <string>

#include "continuum/model_choice.hpp"
#include "continuum/steady_solver.hpp"
#include "continuum/transient_solver.hpp"
#include "coupling/io/result_reader.hpp"
#include "coupling/io/scene_file.hpp"

namespace gouge {

struct ContinuumRun {
  continuum::SteadyProfile profile;  ///< steady, or the transient's final state
  std::optional<continuum::TransientResult> transient;
  continuum::ModelKind model = continuum::ModelKind::ngf;
  std::string reason;     ///< why this model (auto) or "requested"
  std::string state;      ///< steady | stopped | transient | failed
  double porosity = 0.0;  ///< global, 6 d excluded at each wall
  double critical_inertial_number = 0.0;
  std::string regime;          ///< localized | distributed (I against I_c, Eq. 11)
  double band_fraction = 0.0;  ///< share of the layer shearing faster than V/H
  double cpu_seconds = 0.0, wall_seconds = 0.0;
  long steps = 0;
};

/// Solve the scene's continuum problem. `model` overrides [model] kind.
/// Mean porosity of a profile over [exclusion, H - exclusion], each cell weighted by the part
/// of its height inside (cells of a transient differ in height).
double summary_porosity(const continuum::SteadyProfile& profile, double exclusion);

ContinuumRun run_continuum(const Scene& scene, std::optional<continuum::ModelKind> model, bool transient);

/// The result of a run as the result file holds it (what write_continuum_result writes and
/// read_result reads back; the Python module returns it without a file).
ResultFile continuum_result(const std::string& scene_toml, const ContinuumRun& run);
void write_continuum_result(const std::string& path, const std::string& scene_toml, const ContinuumRun& run);

}  // namespace gouge
