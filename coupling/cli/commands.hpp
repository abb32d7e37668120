#pragma once
// The verbs of the `gouge` command line (README, "Command line").
namespace gouge {
/// Parse argv and run the chosen verb; returns the exit status. Throws std::invalid_argument
/// for bad input (exit 2) and other std::exception for failures (exit 1).
int run_command_line(int argc, char** argv);
}  // namespace gouge
