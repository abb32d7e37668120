#include "coupling/io/lammps_output.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace gouge::io {

namespace {

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// Parses every number of `text` into `out`; returns how many, or -1 on a bad token.
long parse_numbers(const std::string& text, std::vector<double>& out) {
  const char* p = text.c_str();
  long count = 0;
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') return count;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || errno == ERANGE) return -1;
    out.push_back(v);
    ++count;
    p = end;
  }
}

}  // namespace

std::size_t DumpFrame::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  std::string have;
  for (const auto& c : columns) have += " " + c;
  throw std::runtime_error("LAMMPS dump: no column " + name + " (columns:" + have + ")");
}

DumpReader::DumpReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) throw std::runtime_error(path + ": cannot open the LAMMPS dump");
}

bool DumpReader::line(std::string& text) {
  if (!std::getline(in_, text)) return false;
  ++line_;
  return true;
}

std::string DumpReader::where() const { return path_ + ":" + std::to_string(line_); }

bool DumpReader::next(DumpFrame& frame) {
  std::string text;
  if (!line(text)) return false;
  if (text.rfind("ITEM: TIMESTEP", 0) != 0) throw std::runtime_error(where() + ": expected ITEM: TIMESTEP");
  if (!line(text)) return false;
  {
    char* end = nullptr;
    const unsigned long long step = std::strtoull(text.c_str(), &end, 10);
    if (end == text.c_str()) throw std::runtime_error(where() + ": bad time step '" + text + "'");
    frame.step = step;
  }
  std::size_t rows = 0;
  while (true) {
    if (!line(text)) return false;
    if (text.rfind("ITEM: NUMBER OF ATOMS", 0) == 0 || text.rfind("ITEM: NUMBER OF ENTRIES", 0) == 0) {
      if (!line(text)) return false;
      char* end = nullptr;
      const unsigned long long n = std::strtoull(text.c_str(), &end, 10);
      if (end == text.c_str() || n > 100000000ULL) throw std::runtime_error(where() + ": bad row count '" + text + "'");
      rows = static_cast<std::size_t>(n);
    } else if (text.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3; ++k)
        if (!line(text)) return false;
    } else if (text.rfind("ITEM: ATOMS", 0) == 0 || text.rfind("ITEM: ENTRIES", 0) == 0) {
      auto names = words(text);
      frame.columns.assign(names.begin() + 2, names.end());
      break;
    } else {
      throw std::runtime_error(where() + ": unexpected line '" + text.substr(0, 60) + "'");
    }
  }
  if (frame.columns.empty()) throw std::runtime_error(where() + ": a frame without columns");
  frame.rows = rows;
  frame.values.clear();
  frame.values.reserve(rows * frame.columns.size());
  for (std::size_t r = 0; r < rows; ++r) {
    if (!line(text)) return false;
    if (parse_numbers(text, frame.values) != static_cast<long>(frame.columns.size()))
      throw std::runtime_error(where() + ": expected " + std::to_string(frame.columns.size()) + " numbers");
  }
  return true;
}

ColumnFile read_column_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the LAMMPS output");
  ColumnFile out;
  std::string text;
  std::size_t number = 0, comments = 0;
  while (std::getline(in, text)) {
    ++number;
    if (text.empty()) continue;
    if (text[0] == '#') {
      if (++comments == 2) {
        auto names = words(text.substr(1));
        out.columns = names;
      }
      continue;
    }
    std::vector<double> row;
    if (parse_numbers(text, row) < 0)
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not a row of numbers");
    if (!out.columns.empty() && row.size() != out.columns.size()) {
      if (in.peek() == EOF) break;  // the last line of a run cut short
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " +
                               std::to_string(out.columns.size()) + " numbers");
    }
    out.rows.push_back(std::move(row));
  }
  if (out.columns.empty()) throw std::runtime_error(path + ": no column names (the second comment line)");
  return out;
}

std::vector<std::vector<double>> ColumnTail::new_rows() {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return rows;  // not written yet
  in.seekg(offset_);
  std::string text;
  while (std::getline(in, text)) {
    if (in.eof()) break;  // no newline yet: the line is still being written
    offset_ = in.tellg();
    ++line_;
    if (text.empty() || text[0] == '#') continue;
    std::vector<double> row;
    if (parse_numbers(text, row) < 0)
      throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": not a row of numbers");
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace gouge::io
