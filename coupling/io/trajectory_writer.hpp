#pragma once
// Particle trajectories in H5MD 1.1 (the 2D layer as a z = 0 slab of a 3D box: dimension 3,
// boundary periodic/none/none, z edge 1 d, as H5MD clients such as MDAnalysis need; radius and angular
// velocity as extra elements) with an XDMF sidecar so ParaView opens them. The file is written
// in SWMR mode and flushed after every frame, so h5py (swmr=True) can read it while the run
// goes on. On resume, frames after the checkpoint are cut before appending.
#include <cstdint>
#include <memory>
#include <string>

#include "dem/shear_run.hpp"

namespace gouge::io {

class TrajectoryWriter {
 public:
  /// Create `path` (or, with `keep_frames` > 0, reopen it keeping that many frames).
  TrajectoryWriter(const std::string& path, const dem::ShearRun& run, std::uint64_t keep_frames);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void append(const dem::ShearRun& run);
  std::uint64_t frames() const;

 private:
  struct Impl;
  void append_frame(const dem::ShearRun& run);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gouge::io
