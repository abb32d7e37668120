#pragma once
// `gouge dem`: prepare (or reuse) a sample, shear it, checkpoint, write the result file.
#include <functional>
#include <string>
#include <vector>

namespace gouge {

struct DemOptions {
  std::string scene_path;
  std::string output = "dem.h5";
  std::vector<std::string> overrides;
  int threads = 1;  ///< 0: auto (a short trial on the run's own state picks the fastest count)
  bool resume = false;
  /// The contact kernel (dem/contact_kernel.hpp): "auto", "scalar" or "avx512". Not part of the
  /// scene or checkpoint: every kernel computes bitwise the same numbers.
  std::string kernel = "auto";
  /// "gouge" (the built-in engine) or "lammps" (the same scene run by LAMMPS: runs/lammps_run.hpp;
  /// its deck and outputs go to OUTPUT's stem + ".lammps/").
  std::string engine = "gouge";
  int ranks = 1;            ///< LAMMPS under mpirun -n ranks
  bool keep_dumps = false;  ///< LAMMPS: keep the per-frame dumps after conversion
  bool quiet = false;
  std::string cache_dir;  ///< empty: io::default_cache_dir()
  /// The scene as TOML text instead of scene_path (scene_path then only names it in messages).
  std::string scene_text;
  /// Called at every sample with (strain, target strain, boundary friction); may throw to stop
  /// the run (its last checkpoint stays).
  std::function<void(double, double, double)> on_sample;
  /// SIGTERM / SIGINT stop the run cleanly: checkpoint at that step, exit stopped_exit_status
  /// (coupling/cli/stop_signals.hpp).
  bool stop_on_signals = true;
};

/// Returns the process exit status (0 ok, 1 run failed, 3 stopped by SIGTERM / SIGINT with a
/// checkpoint); throws std::invalid_argument on bad input.
int run_dem(const DemOptions& options);

}  // namespace gouge
