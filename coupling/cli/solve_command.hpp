#pragma once
// `gouge solve SCENE`: the 1D continuum problem of a scene (steady, or the start-up from rest with
// --transient), written as a result file, one line on stdout with the run's figures.
#include <string>
#include <vector>

namespace gouge {

struct SolveOptions {
  std::string scene_path;
  std::string output = "solve.h5";
  std::string model;  ///< local | ngf | localizing | auto; empty: the scene's [model] kind
  std::string laws;   ///< fit file whose [laws] replace the scene's; empty: none
  std::vector<std::string> overrides;
  bool transient = false;
  bool quiet = false;
};

int run_solve(const SolveOptions& options);

}  // namespace gouge
