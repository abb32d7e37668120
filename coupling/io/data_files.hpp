#pragma once
// The scripts gouge runs (the plot script, the benchmark's SciPy reference): the installed copy
// in PREFIX/share/gouge beside an installed `gouge` (bin/../share/gouge), else the source tree's.
#include <string>

namespace gouge::io {

/// `name` in share/gouge next to the running executable when it is there, else
/// `source_relative` under the source tree gouge was built from.
std::string data_file(const std::string& name, const std::string& source_relative);

}  // namespace gouge::io
