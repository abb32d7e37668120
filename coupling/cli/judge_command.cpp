#include "coupling/cli/judge_command.hpp"

#include <cstdio>

#include "coupling/runs/run_verdict.hpp"

namespace gouge {

int run_judge(const std::vector<std::string>& inputs) {
  std::size_t changed = 0;
  for (const std::string& path : inputs) {
    const io::Rejudged r = io::rejudge_result(path);
    const bool moved = r.old_state != r.new_state;
    changed += moved;
    std::printf("judge %s: %s%s%s%s%s\n", path.c_str(), r.old_state.c_str(), moved ? " -> " : " (unchanged)",
                moved ? r.new_state.c_str() : "", r.reason.empty() ? "" : ": ", r.reason.c_str());
  }
  std::printf("judged %zu results, %zu changed state\n", inputs.size(), changed);
  return 0;
}

}  // namespace gouge
