#include <stdexcept>

#include "coupling/bench.hpp"

namespace gouge {
int run_continuum_bench(const BenchOptions&) {
  throw std::invalid_argument("bench continuum: the continuum solvers are not part of this build yet");
}
}  // namespace gouge
