#pragma once
// `gouge judge RUN.h5...`: each stored DEM result judged again by the current steady-state
// rule (coupling/runs/run_verdict.hpp), its /summary rewritten, one line per file saying
// whether its state changed and why.
#include <string>
#include <vector>

namespace gouge {

int run_judge(const std::vector<std::string>& inputs);

}  // namespace gouge
