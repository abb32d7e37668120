#include "coupling/cli/judge_command.hpp"

#include <cstdio>

#include "coupling/io/result_reader.hpp"
#include "coupling/runs/run_verdict.hpp"

namespace gouge {

int run_judge(const std::vector<std::string>& inputs) {
  std::size_t changed = 0, judged = 0;
  for (const std::string& path : inputs) {
    if (const ResultFile f = read_result(path); f.engine != "dem") {
      std::fprintf(stderr, "gouge judge: skipping %s (a %s result)\n", path.c_str(), f.engine.c_str());
      continue;
    }
    ++judged;
    const io::Rejudged r = io::rejudge_result(path);
    const bool moved = r.old_state != r.new_state;
    changed += moved;
    std::printf("judge %s: %s%s%s%s%s\n", path.c_str(), r.old_state.c_str(), moved ? " -> " : " (unchanged)",
                moved ? r.new_state.c_str() : "", r.reason.empty() ? "" : ": ", r.reason.c_str());
  }
  std::printf("judged %zu results, %zu changed state\n", judged, changed);
  return 0;
}

}  // namespace gouge
