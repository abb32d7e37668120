// Fuzz target: the scene parser with --set overrides. Input: a TOML text, then optionally a
// line "%%" followed by one override (key=value) per line. Every refusal must be a
// std::invalid_argument (exit 2 in the CLI); an accepted scene must survive to_toml and parse
// back to the same text. Anything else (another exception, a crash, a sanitizer report, a hang)
// is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/io/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n%%\n");
  const std::string toml = input.substr(0, split);
  std::vector<std::string> sets;
  if (split != std::string::npos) {
    std::istringstream lines(input.substr(split + 4));
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) sets.push_back(line);
  }
  try {
    const gouge::Scene scene = gouge::parse_scene(toml, sets, "fuzz");
    const std::string text = gouge::to_toml(scene);
    if (gouge::to_toml(gouge::parse_scene(text, {}, "round trip")) != text) std::abort();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
