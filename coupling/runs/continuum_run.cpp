#include "coupling/runs/continuum_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "coupling/io/data_files.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/result_layout.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/model_evidence.hpp"

namespace gouge {

/// A steady SBC state flows slower than this inertial number: "stopped" (as the DEM's
/// run.stop_inertial_number default).
constexpr double stopped_inertial_number = 1e-5;

namespace {

/// The cross-validated accuracy table, read once per process (installed copy or source tree's).
const std::vector<ModelEvidence>& model_evidence() {
  static const std::vector<ModelEvidence> table =
      load_model_evidence(io::data_file("model_accuracy.toml", "data/model_accuracy.toml"));
  return table;
}

/// CPU time of the calling thread (a solve runs on one thread; sweeps run several at once).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

namespace {

/// summary_porosity on n cells of height h (edges k h): the cells inside the window whole, as
/// one plain sum in four partial sums, and the two cut at its ends. The value of the general
/// path below to round-off (its edges come from the centres), without its running sum of edges.
double uniform_summary_porosity(const std::vector<double>& porosity, double h, double bottom, double top) {
  const long n = static_cast<long>(porosity.size());
  const long first = std::clamp(static_cast<long>(std::floor(bottom / h)), 0L, n);  // the cell holding `bottom`
  const long end = std::clamp(static_cast<long>(std::ceil(top / h)), 0L, n);        // one past the cell holding `top`
  if (!(top > bottom) || end <= first) return 0.0;
  auto inside = [&](long k) {
    return std::max(0.0, std::min(static_cast<double>(k + 1) * h, top) - std::max(static_cast<double>(k) * h, bottom));
  };
  if (end - first == 1) return inside(first) > 0 ? porosity[first] : 0.0;
  const double low = inside(first), high = inside(end - 1);
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  long k = first + 1;
  for (; k + 4 <= end - 1; k += 4)
    s0 += porosity[k], s1 += porosity[k + 1], s2 += porosity[k + 2], s3 += porosity[k + 3];
  for (; k < end - 1; ++k) s0 += porosity[k];
  const double whole = static_cast<double>(end - first - 2);
  const double height = low + high + whole * h;
  return height > 0 ? (low * porosity[first] + high * porosity[end - 1] + h * ((s0 + s1) + (s2 + s3))) / height : 0.0;
}

}  // namespace

double summary_porosity(const continuum::SteadyProfile& p, double exclusion) {
  if (p.cell_width > 0 && p.porosity.size() == p.y.size())
    return uniform_summary_porosity(p.porosity, p.cell_width, exclusion, p.thickness - exclusion);
  // Cell edges from the centres (edge_0 = 0, edge_{k+1} = 2 y_k - edge_k): a transient's cells
  // have the heights their porosity gives them.
  double sum = 0, height = 0, lower = 0;
  for (std::size_t k = 0; k < p.y.size(); ++k) {
    const double upper = 2.0 * p.y[k] - lower;
    const double inside = std::min(upper, p.thickness - exclusion) - std::max(lower, exclusion);
    if (inside > 0) sum += p.porosity[k] * inside, height += inside;
    lower = upper;
  }
  return height > 0 ? sum / height : 0.0;
}

ContinuumRun run_continuum(const Scene& scene, std::optional<continuum::ModelKind> model, bool transient) {
  using namespace continuum;
  ContinuumRun out;
  const double cpu0 = thread_cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const double N = scene.dem.loading.normal_stress, H = scene.dem.sample.layer.thickness;
  ModelSpec spec = scene.model;
  if (model) spec.kind = *model;
  const bool rate = scene.dem.loading.mode == dem::LoadingMode::rate;
  const double V = rate ? dem::resolved_wall_velocity(scene.dem.loading, H) : 0.0;
  const double mu_applied = rate ? 0.0 : scene.dem.loading.stress_ratio.value_or(0.0);
  out.reason = "requested";
  if (spec.kind == ModelKind::automatic) {
    const double inertial = rate ? inertial_number_of(V / H, N) : inertial_number_for(scene.laws.friction, mu_applied);
    const std::optional<EvidenceChoice> evidence =
        choose_by_evidence(model_evidence(), rate, inertial, H, spec.auto_accuracy, spec.auto_profile_accuracy);
    if (evidence) {
      out.reason = evidence->reason;
      if (evidence->model == "local") {
        spec.kind = ModelKind::local;
      } else if (evidence->model == "localizing") {
        spec.kind = ModelKind::localizing;
      } else if (evidence->model == "ngf_fitted") {
        Scene fitted = scene;
        const std::string fit_path = io::data_file("ngf_fit.toml", "data/calibration/ngf_fit.toml");
        apply_fit_model(fitted, fit_path);
        spec = fitted.model;
        spec.kind = ModelKind::ngf;
        char text[200];
        std::snprintf(text, sizeof text, " (A = %.4g, wall fluidity ratios %.4g / %.4g from %s)",
                      spec.nonlocal_amplitude, spec.bottom.fluidity_ratio.value_or(0.0),
                      spec.top.fluidity_ratio.value_or(0.0), fit_path.c_str());
        out.reason += text;
      } else {
        spec.kind = ModelKind::ngf;
      }
    } else {
      const Column probe = make_column(scene.laws, spec, N, H);
      const double mu = rate ? friction(scene.laws.friction, inertial) : mu_applied;
      const ModelChoice choice = choose_model(probe, scene.laws, rate, mu, inertial, spec.auto_accuracy, spec, V);
      spec.kind = choice.kind;
      char text[160];
      std::snprintf(text, sizeof text,
                    "no cross-validated evidence for H = %g, I = %.3g (data/model_accuracy.toml): ", H, inertial);
      out.reason = text + choice.reason;
    }
  }
  if (spec.kind == ModelKind::localizing) spec.form = FluidityForm::henann_kamrin;
  out.model = spec.kind;
  const Column column = make_column(scene.laws, spec, N, H);
  if (transient) {
    TransientOptions o;
    o.drive = rate ? Drive::rate : Drive::stress;
    o.wall_velocity = V;
    o.shear_stress = mu_applied * N;
    TransientResult r = solve_transient(column, spec, o);
    out.profile = r.final_profile;
    out.state = to_string(r.state);
    out.steps = r.steps;
    if (r.state == TransientState::failed) out.profile.message = r.message;
    out.transient = std::move(r);
  } else {
    out.profile = rate ? solve_steady_rate(column, V, spec) : solve_steady_stress(column, mu_applied, spec);
    out.state = out.profile.status == SolveStatus::converged ? "steady" : "failed";
    // Stopped: I below stopped_inertial_number, the DEM's run.stop_inertial_number default
    // (a Newton result is never exactly zero; a wall-fed creep below yield counts as stopped).
    if (!rate && out.profile.status == SolveStatus::converged && out.profile.inertial_number < stopped_inertial_number)
      out.state = "stopped";
    out.steps = out.profile.iterations;
  }
  out.porosity = summary_porosity(out.profile, std::min(6.0, 0.25 * out.profile.thickness));  // as the DEM's default
  out.critical_inertial_number = critical_inertial_number(scene.laws);
  out.regime = out.profile.inertial_number < out.critical_inertial_number ? "localized" : "distributed";
  out.band_fraction =
      band_fraction(out.profile.shear_rate, out.profile.wall_velocity / std::max(out.profile.thickness, 1e-300));
  out.cpu_seconds = thread_cpu_seconds() - cpu0;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

ResultFile continuum_result(const std::string& toml, const ContinuumRun& run) {
  ResultFile r;
  r.engine = "continuum";
  r.state = run.state;
  r.scene_toml = toml;
  const auto& p = run.profile;
  r.text = {{"state", run.state},
            {"message", p.message},
            {"model", continuum::to_string(run.model)},
            {"model_reason", run.reason},
            {"regime", run.regime}};
  r.summary = {{"inertial_number", p.inertial_number},
               {"friction", p.friction},
               {"porosity", run.porosity},
               {"normal_stress", p.normal_stress},
               {"wall_velocity", p.wall_velocity},
               {"thickness", p.thickness},
               {"critical_inertial_number", run.critical_inertial_number},
               {"band_fraction", run.band_fraction},
               {"roots", static_cast<double>(p.roots)},
               {"steps", static_cast<double>(run.steps)},
               {"cpu_seconds", run.cpu_seconds},
               {"wall_seconds", run.wall_seconds},
               {"threads", 1.0}};
  r.y = p.y;
  r.velocity_x = p.velocity;
  r.shear_rate = p.shear_rate;
  r.porosity = p.porosity;
  r.profiles = {{"y", p.y},
                {"velocity_x", p.velocity},
                {"shear_rate", p.shear_rate},
                {"porosity", p.porosity},
                {"fluidity", p.fluidity},
                {"stress_xy", std::vector<double>(p.y.size(), p.friction * p.normal_stress)},
                {"stress_yy", std::vector<double>(p.y.size(), p.normal_stress)}};
  if (run.transient) {
    const auto& t = *run.transient;
    // IDA's counters (steps is already there).
    r.summary.insert({{"ida_residuals", static_cast<double>(t.residuals)},
                      {"ida_jacobians", static_cast<double>(t.jacobians)},
                      {"ida_error_test_failures", static_cast<double>(t.error_test_failures)},
                      {"ida_convergence_failures", static_cast<double>(t.convergence_failures)}});
    r.series = {{"time", t.time},
                {"strain", t.strain},
                {"top_velocity_x", t.top_velocity_x},
                {"thickness", t.thickness},
                {"friction_boundary", t.friction_boundary},
                {"porosity", t.porosity},
                {"com_velocity_x", t.com_velocity_x}};
  }
  return r;
}

void write_continuum_result(const std::string& path, const std::string& toml, const ContinuumRun& run) {
  using namespace io;
  if (run.state == "failed") {
    for (double v : run.profile.velocity)
      if (!std::isfinite(v))
        throw std::runtime_error("continuum solve failed with non-finite values: " + run.profile.message);
  }
  const ResultFile r = continuum_result(toml, run);
  {
    H5Handle file = create_memory_file();
    write_scene_group(file, toml, r.engine);
    {
      H5Handle g = create_group(file, "summary");
      for (const auto& [name, value] : r.text) write_attribute(g, name, value);
      for (const auto& [name, value] : r.summary) write_attribute(g, name, value);
    }
    {
      H5Handle g = create_group(file, "profiles");
      for (const auto& [name, values] : r.profiles) write_dataset(g, name, values);
    }
    if (!r.series.empty()) {
      H5Handle g = create_group(file, "series");
      for (const auto& [name, values] : r.series) write_dataset(g, name, values);
    }
    save_memory_file(file, path);
  }
}

}  // namespace gouge
