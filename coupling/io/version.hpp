#pragma once
// Version and build identity printed by every command and stored in result files.
#include <string>

namespace gouge {
std::string version();  ///< "0.1.0 (git abc1234)"
std::string now_iso8601();
}  // namespace gouge
