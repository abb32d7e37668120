#pragma once
// Readers of LAMMPS' own text outputs: dump files (`dump custom`: ITEM: ATOMS ...; `dump
// local`: ITEM: ENTRIES ...) frame by frame, and the column files of `fix ave/time`. Malformed
// input is refused with std::runtime_error naming the file and the line.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace gouge::io {

/// One frame of a dump: its step, the column names of its rows and the rows, flat.
struct DumpFrame {
  std::uint64_t step = 0;
  std::vector<std::string> columns;
  std::size_t rows = 0;
  std::vector<double> values;  ///< rows x columns.size()
  double at(std::size_t row, std::size_t column) const { return values[row * columns.size() + column]; }
  /// Index of a column by name; throws naming the file's columns when absent.
  std::size_t column(const std::string& name) const;
};

class DumpReader {
 public:
  explicit DumpReader(const std::string& path);
  /// The next frame; false at the end of the file. A frame cut short at the end (a run still
  /// writing, or killed) ends the file too.
  bool next(DumpFrame& frame);

 private:
  bool line(std::string& text);
  std::string where() const;
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
};

/// A `fix ave/time` file: the names from its second comment line and one row per output.
struct ColumnFile {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};
ColumnFile read_column_file(const std::string& path);

/// The same file read as it grows: each call returns the rows completed (newline written) since
/// the last one; comment lines are skipped, a row that is not numbers is refused by file:line.
class ColumnTail {
 public:
  explicit ColumnTail(std::string path) : path_(std::move(path)) {}
  std::vector<std::vector<double>> new_rows();

 private:
  std::string path_;
  std::streamoff offset_ = 0;
  std::size_t line_ = 0;
};

}  // namespace gouge::io
