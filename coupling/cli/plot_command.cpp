#include "coupling/cli/plot_command.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "coupling/io/data_files.hpp"

namespace gouge {

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

void add_option(std::string& cmd, const char* flag, const std::string& value) {
  if (!value.empty()) cmd += std::string(" ") + flag + " " + quoted(value);
}

}  // namespace

int run_plot(const PlotOptions& o) {
  for (const auto& f : o.inputs)
    if (!std::filesystem::exists(f)) throw std::invalid_argument(f + ": result file not found");
  std::string cmd = "/usr/bin/python3 " + quoted(io::data_file("gouge_plot.py", "coupling/plot/gouge_plot.py")) +
                    " -o " + quoted(o.folder);
  add_option(cmd, "--laws", o.laws);
  add_option(cmd, "--precision", o.precision);
  add_option(cmd, "--stability", o.stability);
  add_option(cmd, "--sweep", o.sweep);
  add_option(cmd, "--compare", o.compare);
  for (const auto& f : o.inputs) cmd += " " + quoted(f);
  const int status = std::system(cmd.c_str());
  if (status != 0)
    throw std::runtime_error("plotting failed (needs /usr/bin/python3 with python3-matplotlib and python3-h5py)");
  return 0;
}

}  // namespace gouge
