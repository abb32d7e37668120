#pragma once
// `gouge plot RESULT...`: PNG figures from result files, drawn by coupling/plot/gouge_plot.py
// under /usr/bin/python3 (python3-matplotlib, python3-h5py).
#include <string>
#include <vector>

namespace gouge {

struct PlotOptions {
  std::vector<std::string> inputs;
  std::string folder = "figures";
  std::string laws;       ///< fit file drawn over the data
  std::string precision;  ///< CSV of `gouge bench precision --output`
  std::string stability;  ///< CSV of `gouge bench stability --output`
  std::string sweep;      ///< table.csv of a continuum sweep over layer.thickness
  std::string compare;    ///< comparison file of `gouge compare -o`
};

int run_plot(const PlotOptions& options);

}  // namespace gouge
