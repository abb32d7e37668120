#include "coupling/cli/dem_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "coupling/cli/progress.hpp"
#include "coupling/cli/stop_signals.hpp"
#include "coupling/io/checkpoint.hpp"
#include "coupling/io/scene_file.hpp"
#include "coupling/io/trajectory_writer.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/dem_result.hpp"
#include "coupling/runs/lammps_run.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/run_summary.hpp"

namespace gouge {

namespace {

class OutputObserver : public dem::RunObserver {
 public:
  OutputObserver(const DemOptions& o, std::string toml, std::string checkpoint)
      : options_(o), toml_(std::move(toml)), checkpoint_(std::move(checkpoint)), progress_("dem", o.quiet) {}
  void sampled(const dem::ShearRun& run) override {
    // With run.until_steady the run may go on to its cap: progress is shown against the cap.
    const double target = run.scene.run.until_steady ? run.scene.run.strain_cap() : run.scene.run.strain;
    char detail[128];
    std::snprintf(detail, sizeof detail, "strain %.3f/%.3g%s  t=%.4g  mu=%.3f", run.strain(), target,
                  run.scene.run.until_steady ? " (or steady)" : "", run.system.time,
                  run.series.back().friction_boundary);
    progress_.update(std::min(1.0, run.strain() / target), detail);
    if (options_.on_sample) options_.on_sample(run.strain(), run.scene.run.strain, run.series.back().friction_boundary);
  }
  void trajectory_frame(const dem::ShearRun& run) override {
    if (trajectory_) trajectory_->append(run);
  }
  void open_trajectory(const dem::ShearRun& run, std::uint64_t keep) {
    const std::filesystem::path out(options_.output);
    const std::string path = (out.parent_path() / (out.stem().string() + "-traj.h5")).string();
    trajectory_ = std::make_unique<io::TrajectoryWriter>(path, run, keep);
  }
  void checkpoint(const dem::ShearRun& run) override {
    io::save_checkpoint(checkpoint_, run, toml_);
    io::write_dem_result(options_.output, toml_, run, dem::summarise(run));
  }
  bool stop_requested(const dem::ShearRun&) override { return options_.stop_on_signals && StopSignals::requested(); }
  Progress& progress() { return progress_; }

 private:
  const DemOptions& options_;
  std::string toml_, checkpoint_;
  Progress progress_;
  std::unique_ptr<io::TrajectoryWriter> trajectory_;
};

/// Conversion of LAMMPS' frames: progress, and the result file rewritten at each checkpoint
/// interval (no gouge checkpoint: the state has no contact springs to resume from).
class LammpsObserver : public dem::RunObserver {
 public:
  LammpsObserver(const DemOptions& o, std::string toml) : options_(o), toml_(std::move(toml)) {}
  void sampled(const dem::ShearRun& run) override {
    if (options_.on_sample) options_.on_sample(run.strain(), run.scene.run.strain, run.series.back().friction_boundary);
  }
  void checkpoint(const dem::ShearRun& run) override {
    io::write_dem_result(options_.output, toml_, run, dem::summarise(run), "lammps");
  }

 private:
  const DemOptions& options_;
  std::string toml_;
};

void print_summary(const std::string& output, const dem::ShearRun& run, const dem::RunSummary& s) {
  std::printf(
      "dem %s: state=%s I=%.4g mu=%.4f+-%.4f (stress %.4f) phi=%.5f+-%.5f slip_bottom=%.3f slip_top=%.3f "
      "bulk_rate/(V/H)=%.3f grains=%zu steps=%llu cpu=%.1fs\n",
      output.c_str(), dem::to_string(s.state), s.inertial_number.value, s.friction.value, s.friction.error,
      s.friction_stress.value, s.porosity.value, s.porosity.error, s.slip_bottom.value, s.slip_top.value,
      s.nominal_shear_rate != 0 ? s.bulk_shear_rate.value / s.nominal_shear_rate : 0.0, run.system.grains.free_count,
      static_cast<unsigned long long>(run.system.step), run.cpu_seconds);
  if (!s.reason.empty()) std::printf("  not steady: %s\n", s.reason.c_str());
  if (s.momentum_balance == "violated")
    std::printf("  momentum balance violated: stress-tensor friction %.4f+-%.4f, boundary %.4f+-%.4f\n",
                s.friction_stress.value, s.friction_stress.error, s.friction_boundary.value, s.friction_boundary.error);
}

/// The run as LAMMPS computes it (runs/lammps_run.hpp); its deck goes next to the result.
int run_with_lammps(const DemOptions& o, const std::string& toml, dem::ShearRun& run) {
  const std::filesystem::path out(o.output);
  const std::string folder = (out.parent_path() / (out.stem().string() + ".lammps")).string();
  LammpsObserver observer(o, toml);
  Progress progress("lammps", o.quiet);
  LammpsOptions lo;
  lo.folder = folder;
  lo.ranks = o.ranks;
  lo.keep_dumps = o.keep_dumps;
  lo.on_progress = [&](double strain) {
    char detail[96];
    std::snprintf(detail, sizeof detail, "strain %.3f/%.3g", strain, run.scene.run.strain);
    progress.update(std::min(1.0, strain / run.scene.run.strain), detail);
  };
  LammpsOutcome outcome;
  try {
    outcome = run_lammps_shear(run, lo, observer);
  } catch (const dem::BlowUp& e) {
    progress.finish();
    std::fprintf(stderr, "gouge dem --engine lammps: at step %llu: %s (LAMMPS' files in %s)\n",
                 static_cast<unsigned long long>(e.step), e.what(), folder.c_str());
    return 1;
  }
  progress.finish();
  run.system.threads = o.ranks;
  const dem::RunSummary s = dem::summarise(run);
  io::write_dem_result(o.output, toml, run, s, "lammps");
  std::fprintf(stderr, "lammps: %s (in %s): %zu frames, LAMMPS %.1f s CPU, %.1f s wall; conversion %.1f s\n",
               outcome.command.c_str(), folder.c_str(), outcome.frames, outcome.cpu_seconds, outcome.wall_seconds,
               outcome.convert_seconds);
  print_summary(o.output, run, s);
  if (outcome.exit_status != 0) {
    std::fprintf(stderr,
                 "gouge dem --engine lammps: LAMMPS exited with status %d; see %s/log.lammps and %s/lammps.out\n",
                 outcome.exit_status, folder.c_str(), folder.c_str());
    return 1;
  }
  return 0;
}

/// The options checked against each other; the contact kernel they ask for.
dem::ContactKernel checked_kernel(const DemOptions& o) {
  if (o.threads < 0 || o.threads > 256)
    throw std::invalid_argument("--threads = " + std::to_string(o.threads) + ": allowed range [1, 256] or auto");
  if (o.engine != "gouge" && o.engine != "lammps")
    throw std::invalid_argument("--engine = " + o.engine + ": allowed gouge or lammps");
  if (o.engine == "gouge" && o.ranks != 1)
    throw std::invalid_argument("--ranks = " + std::to_string(o.ranks) + ": only with --engine lammps (use --threads)");
  if (o.engine == "gouge" && o.keep_dumps) throw std::invalid_argument("--keep-dumps: only with --engine lammps");
  if (o.engine == "lammps" && o.resume)
    throw std::invalid_argument("--resume: not available with --engine lammps (rerun LAMMPS' deck, or the command)");
  if (o.kernel != "auto" && o.kernel != "scalar" && o.kernel != "avx512")
    throw std::invalid_argument("--kernel = " + o.kernel + ": allowed auto, scalar or avx512");
  if (o.kernel == "avx512" && !dem::avx512_available())
    throw std::invalid_argument("--kernel = avx512: this CPU lacks AVX-512F/DQ (allowed here: auto, scalar)");
  if (o.engine == "lammps" && o.kernel != "auto") throw std::invalid_argument("--kernel: only with --engine gouge");
  return dem::resolve_kernel(dem::parse_kernel(o.kernel));
}

/// The run stored in `checkpoint`, on `scene`'s run-control keys; refused when any key that
/// shaped the stored part differs.
dem::ShearRun resumed_run(const DemOptions& o, const Scene& scene, const std::string& checkpoint) {
  std::string stored;
  dem::ShearRun run = io::load_checkpoint(checkpoint, stored, o.threads);
  // Run-control keys may change on resume (a longer run, another blow-up guard, checkpoint
  // interval or time limit); every key that shaped the stored part must be the same. The
  // continuum's [laws] and [model] do not shape a DEM run: they are not compared (a new
  // continuum default would otherwise refuse every checkpoint written before it).
  Scene stored_scene = parse_scene(stored, {}, checkpoint);
  const dem::RunSpec& now = scene.dem.run;
  Scene physical = scene;
  for (Scene* s : {&physical, &stored_scene}) {
    dem::reset_run_control(s->dem.run);
    s->laws = continuum::Laws{};
    s->model = continuum::ModelSpec{};
  }
  if (to_toml(stored_scene) != to_toml(physical))
    throw std::invalid_argument("--resume: the scene differs from the one in " + checkpoint +
                                " (resume needs the same scene and --set values; only the run-control keys "
                                "run.strain, run.max_strain, run.until_steady, run.max_overlap, "
                                "run.checkpoint_every, run.max_time, run.steady_drift_z "
                                "and run.steady_min_samples may change)");
  const bool finished = run.state == dem::RunState::steady || run.state == dem::RunState::transient;
  const bool time_left = now.max_time == 0 || run.system.time < now.max_time;
  run.scene = scene.dem;
  // A run that ended at its strain cap is "finished" (RunState::steady) whatever its verdict:
  // with run.until_steady it goes on to the new cap unless the verdict, under the new keys,
  // says steady.
  const bool verdict_steady = finished && dem::summarise(run).state == dem::RunState::steady;
  const double target = now.until_steady && !verdict_steady ? now.strain_cap() : now.strain;
  if (finished && run.strain() < target && time_left) {
    run.state = dem::RunState::running;
    std::fprintf(stderr, "extending the finished run from strain %.4f to %.4f\n", run.strain(), target);
  }
  // Another thread count only re-splits the rows: the list, every spring and the reference
  // positions stay as stored.
  const int stored_threads = run.system.threads;
  dem::use_threads(run.system, o.threads);
  std::size_t springs = 0;
  for (double lambda : run.system.list.spring) springs += lambda != 0.0;
  std::fprintf(stderr,
               "resuming at strain %.4f (step %llu) on %d thread(s), stored with %d; %zu contact springs kept\n",
               run.strain(), static_cast<unsigned long long>(run.system.step), o.threads, stored_threads, springs);
  return run;
}

/// The scene's prepared sample, from the cache or prepared now (and cached); none when a stop
/// signal came during the preparation.
std::optional<dem::System> prepared_sample(const DemOptions& o, const Scene& scene) {
  const std::string cache_dir = o.cache_dir.empty() ? io::default_cache_dir() : o.cache_dir;
  std::filesystem::create_directories(cache_dir);
  const std::string sample_path = io::sample_cache_path(scene.dem.sample, cache_dir);
  if (std::filesystem::exists(sample_path)) return io::load_sample(sample_path);
  if (!o.quiet)
    std::fprintf(stderr, "preparing sample (seed %llu) ...\n", static_cast<unsigned long long>(scene.dem.sample.seed));
  // Always on one thread: the sample for a seed is one sample, whatever --threads says (the
  // cache key holds no thread count).
  dem::PreparationOptions prep;
  prep.threads = 1;
  if (o.stop_on_signals) prep.stop_requested = [] { return StopSignals::requested(); };
  dem::System sample;
  try {
    sample = dem::prepare_sample(scene.dem.sample, prep);
  } catch (const dem::StopRequested& e) {
    // Nothing to checkpoint yet: the sample is prepared anew by the next run (or --resume).
    std::fprintf(stderr,
                 "gouge dem: stopped by %s while preparing the sample (seed %llu, %s); no run had started, "
                 "nothing is kept: run it again (or --resume) to start afresh\n",
                 StopSignals::signal_name(), static_cast<unsigned long long>(scene.dem.sample.seed), e.what());
    return std::nullopt;
  }
  if (!o.quiet) {
    const dem::LayerSpec& layer = scene.dem.sample.layer;
    std::fprintf(stderr, "prepared sample: H = %.3f, porosity %.4f (dense-state band [%.4f, %.4f], phi_qs %.4f)\n",
                 sample.thickness(), dem::prepared_porosity(sample), prep.lowest(layer.length, layer.thickness),
                 prep.highest(layer.length, layer.thickness), prep.dense_porosity);
  }
  io::save_sample(sample_path, sample);
  return sample;
}

/// --threads auto: the count `choice` names (a trial on the run's own state when none was made
/// before), said on stderr.
void use_auto_threads(dem::ShearRun& run, std::optional<dem::ThreadChoice>& choice) {
  if (!choice) choice = dem::fastest_thread_count(run.system);
  if (run.system.threads != choice->threads) dem::use_threads(run.system, choice->threads);
  std::fprintf(stderr, "threads auto: %d (trial of %llu steps on this run's state:", choice->threads,
               static_cast<unsigned long long>(choice->trial_steps));
  for (std::size_t k = 0; k < choice->rates.size(); ++k)
    std::fprintf(stderr, " %zu thread(s) %.3g particle-steps/s%s", k + 1, choice->rates[k],
                 k + 1 < choice->rates.size() ? "," : ")\n");
}

/// The run stepped by gouge's engine to its end (or a stop signal), checkpointed and written.
int run_with_gouge(const DemOptions& o, const Scene& scene, const std::string& toml, const std::string& checkpoint,
                   dem::ShearRun& run) {
  OutputObserver observer(o, toml, checkpoint);
  if (scene.dem.run.trajectory_every > 0) observer.open_trajectory(run, o.resume ? run.trajectory_frames : 0);
  try {
    dem::run_shear(run, observer);
  } catch (const dem::BlowUp& e) {
    observer.progress().finish();
    const bool kept = std::filesystem::exists(checkpoint);
    std::fprintf(stderr, "gouge dem: numerical blow-up at step %llu: %s; %s%s\n",
                 static_cast<unsigned long long>(e.step), e.what(),
                 kept ? "last checkpoint kept in " : "no checkpoint was written before it",
                 kept ? checkpoint.c_str() : "");
    return 1;
  }
  observer.progress().finish();
  const dem::RunSummary s = dem::summarise(run);
  io::save_checkpoint(checkpoint, run, toml);
  io::write_dem_result(o.output, toml, run, s);
  if (o.stop_on_signals && StopSignals::requested() && run.state == dem::RunState::running) {
    std::fprintf(stderr,
                 "gouge dem: stopped by %s at strain %.4f (step %llu); checkpoint %s, result %s; continue with "
                 "--resume\n",
                 StopSignals::signal_name(), run.strain(), static_cast<unsigned long long>(run.system.step),
                 checkpoint.c_str(), o.output.c_str());
    return stopped_exit_status;
  }
  print_summary(o.output, run, s);
  return 0;
}

}  // namespace

int run_dem(const DemOptions& o) {
  const Scene scene = o.scene_text.empty() ? load_scene(o.scene_path, o.overrides)
                                           : parse_scene(o.scene_text, o.overrides, o.scene_path);
  const std::string toml = to_toml(scene);
  const dem::ContactKernel kernel = checked_kernel(o);
  const std::string checkpoint = o.output + ".ckpt";
  const int threads = std::max(1, o.threads);  // auto: decided below, on the run's own state
  if (o.engine == "lammps")
    std::fprintf(stderr, "gouge %s  dem %s -> %s  engine lammps, ranks %d\n", version().c_str(), o.scene_path.c_str(),
                 o.output.c_str(), o.ranks);
  else
    std::fprintf(stderr, "gouge %s  dem %s -> %s  threads %s, kernel %s\n", version().c_str(), o.scene_path.c_str(),
                 o.output.c_str(), o.threads == 0 ? "auto" : std::to_string(o.threads).c_str(),
                 dem::kernel_name(kernel).c_str());

  // From here on SIGTERM / SIGINT only ask the run to stop (a signal during the preparation
  // stops it at its first steps, with a checkpoint).
  std::optional<StopSignals> signals;
  if (o.stop_on_signals && o.engine == "gouge") signals.emplace();
  dem::ShearRun run;
  std::optional<dem::ThreadChoice> auto_threads;
  if (o.resume && std::filesystem::exists(checkpoint)) {
    run = resumed_run(o, scene, checkpoint);
  } else {
    std::optional<dem::System> sample = prepared_sample(o, scene);
    if (!sample) return stopped_exit_status;
    // --threads auto decides on the adopted sample, before the settling under N: the whole
    // run then steps on the chosen count, settling included, and computes what a run given
    // that count computes, bit for bit.
    if (o.threads == 0 && o.engine == "gouge") {
      dem::System probe = dem::adopt_sample(scene.dem, *sample, 1);
      probe.workspace.kernel = kernel;
      auto_threads = dem::fastest_thread_count(probe);
    }
    run = dem::start_shear(scene.dem, std::move(*sample), auto_threads ? auto_threads->threads : threads);
  }
  if (o.engine == "lammps") return run_with_lammps(o, toml, run);
  run.system.workspace.kernel = kernel;
  if (o.threads == 0) use_auto_threads(run, auto_threads);
  return run_with_gouge(o, scene, toml, checkpoint, run);
}

}  // namespace gouge
