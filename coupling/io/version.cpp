#include "coupling/io/version.hpp"

#include <ctime>

namespace gouge {
std::string version() { return std::string(GOUGE_VERSION) + " (git " + GOUGE_GIT_HASH + ")"; }
std::string now_iso8601() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}
}  // namespace gouge
