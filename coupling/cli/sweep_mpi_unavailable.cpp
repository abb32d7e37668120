// Built when CMake finds no MPI: `gouge sweep --mpi` says so instead of running.
#include <stdexcept>

#include "coupling/cli/sweep_mpi.hpp"

namespace gouge {

int run_dem_sweep_mpi(const SweepOptions&) {
  throw std::invalid_argument(
      "--mpi: this gouge was built without MPI (install libopenmpi-dev, reconfigure and rebuild); "
      "local worker processes (processes = N in the sweep file) need no MPI");
}

}  // namespace gouge
