// Readers of LAMMPS' text outputs: frames, cut-short files, and malformed lines refused with
// the file and line. (The engine test reads files LAMMPS itself wrote.)
#include "coupling/io/lammps_output.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace gouge::io {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("gouge-lammps-output-" + name);
  std::ofstream(path) << text;
  return path.string();
}

const char* two_frames =
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp mm pp\n0 1\n0 1\n-0.5 0.5\n"
    "ITEM: ATOMS id x y\n1 0.5 0.25\n2 0.75 1e-3\n"
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp mm pp\n0 1\n0 1\n-0.5 0.5\n"
    "ITEM: ENTRIES c_a[1] c_a[2]\n3 -4.5e-05\n";

TEST(LammpsOutput, ReadsAtomAndLocalFrames) {
  DumpReader reader(write("two", two_frames));
  DumpFrame f;
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.step, 0u);
  ASSERT_EQ(f.rows, 2u);
  EXPECT_DOUBLE_EQ(f.at(1, f.column("y")), 1e-3);
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.step, 100u);
  EXPECT_EQ(f.columns.size(), 2u);
  EXPECT_DOUBLE_EQ(f.at(0, 1), -4.5e-5);
  EXPECT_FALSE(reader.next(f));
  EXPECT_THROW(f.column("vx"), std::runtime_error);
}

TEST(LammpsOutput, AFrameCutShortEndsTheFile) {
  std::string text = two_frames;
  text.resize(text.size() - 5);  // the last row incomplete: a run still writing, or killed
  DumpReader reader(write("cut", text.substr(0, text.rfind('\n'))));
  DumpFrame f;
  EXPECT_TRUE(reader.next(f));
  EXPECT_FALSE(reader.next(f));
}

TEST(LammpsOutput, MalformedRowsNameTheFileAndLine) {
  std::string text = two_frames;
  text.replace(text.find("0.75"), 4, "x.75");
  DumpReader reader(write("bad", text));
  DumpFrame f;
  try {
    reader.next(f);
    FAIL() << "a bad number was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gouge-lammps-output-bad:11"), std::string::npos) << e.what();
  }
  DumpReader wrong(write("notdump", "hello\n"));
  EXPECT_THROW(wrong.next(f), std::runtime_error);
  EXPECT_THROW(DumpReader("/nonexistent/dump"), std::runtime_error);
}

TEST(LammpsOutput, ColumnFileOfFixAveTime) {
  const ColumnFile c = read_column_file(
      write("ave", "# Time-averaged data for fix w\n# TimeStep v_a c_b[1]\n10 1.5 -2\n20 2.5 -3\n30 3"));
  ASSERT_EQ(c.columns.size(), 3u);
  EXPECT_EQ(c.columns[1], "v_a");
  ASSERT_EQ(c.rows.size(), 2u);  // the cut-short last line is dropped
  EXPECT_DOUBLE_EQ(c.rows[1][2], -3.0);
  EXPECT_THROW(read_column_file(write("ave-bad", "# a\n# TimeStep v_a\n10 1\n20 z\n30 2\n")), std::runtime_error);
  EXPECT_THROW(read_column_file(write("ave-none", "10 1\n")), std::runtime_error);
}

TEST(LammpsOutput, ColumnTailReturnsRowsAsTheyAreCompleted) {
  const std::string path = write("tail", "# Time-averaged data\n# TimeStep v_a\n10 1.5\n20 2");
  ColumnTail tail(path);
  auto rows = tail.new_rows();
  ASSERT_EQ(rows.size(), 1u);  // "20 2" has no newline yet
  EXPECT_DOUBLE_EQ(rows[0][1], 1.5);
  std::ofstream(path, std::ios::app) << ".5\n30 3\n";
  rows = tail.new_rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0][1], 2.5);
  EXPECT_DOUBLE_EQ(rows[1][0], 30.0);
  EXPECT_TRUE(tail.new_rows().empty());
  std::ofstream(path, std::ios::app) << "40 z\n";
  try {
    tail.new_rows();
    FAIL() << "a bad row was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gouge-lammps-output-tail:6"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(ColumnTail("/nonexistent/walls.txt").new_rows().empty());
}

}  // namespace
}  // namespace gouge::io
