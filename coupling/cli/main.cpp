// gouge: the command line. Each verb fills its options and calls one function; errors end
// here: bad input exits 2, a failed run exits 1 (see README, "Command line").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "coupling/cli/commands.hpp"

int main(int argc, char** argv) {
  try {
    return gouge::run_command_line(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "gouge: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gouge: %s\n", e.what());
    return 1;
  }
}
