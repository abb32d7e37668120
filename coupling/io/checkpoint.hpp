#pragma once
// Checkpoints of DEM runs and the cache of prepared samples: a binary image of the state,
// versioned and checksummed, written to a temporary file and renamed into place so that a
// killed run never leaves a torn checkpoint. Holds grains, walls, contact springs, the
// neighbour list, clock, measurement accumulators and output counters, so that a resumed run
// continues bit for bit.
#include <cstdint>
#include <string>

#include "coupling/io/atomic_file.hpp"
#include "dem/shear_run.hpp"
#include "dem/system.hpp"

namespace gouge::io {

/// Moves whenever the engine or its measurements change what a resumed run would compute, so a
/// checkpoint is never continued by a gouge that computes differently. 6: snapshots uniform in
/// time, the verdict of dem/run_summary.hpp, run.until_steady. 7: a team's rows split by their
/// cost (dem::row_cost), not by their entries: two or more threads sum forces in another order;
/// one thread computes as in 6. 8: members after a team's first also pay for summing their
/// force buffers (dem::buffer_sum_cost) in that split; one thread computes as in 6.
inline constexpr std::uint32_t checkpoint_version = 8;
/// The oldest version whose one-thread engine computes as this one: such a checkpoint resumes
/// on one thread (and only there), and its cached samples (prepared on one thread) are used.
inline constexpr std::uint32_t one_thread_checkpoint_version = 6;

void save_checkpoint(const std::string& path, const dem::ShearRun& run, const std::string& scene_toml);
/// The run stored in `path`, to be continued on `resume_threads` threads (0: not yet known, as
/// for --threads auto, which is then treated as more than one). Throws std::runtime_error for
/// a missing, torn or foreign file, and for one whose version computes differently on that
/// many threads (checkpoint_version; one_thread_checkpoint_version on one thread).
dem::ShearRun load_checkpoint(const std::string& path, std::string& scene_toml, int resume_threads);

void save_sample(const std::string& path, const dem::System& system);
dem::System load_sample(const std::string& path);

/// Cache file name for a sample spec (a hash of every field that shapes the sample).
std::string sample_cache_path(const dem::SampleSpec& spec, const std::string& cache_dir);
/// $GOUGE_CACHE_DIR, else $XDG_CACHE_HOME/gouge, else ~/.cache/gouge (created if needed).
std::string default_cache_dir();

}  // namespace gouge::io
