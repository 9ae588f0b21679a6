// A small CSV reader for the run directory's history.csv and cracks.csv (docs/OUTPUTS.md).
#pragma once

#include <string>
#include <vector>

namespace rl::render {

// All cells as text, rows checked to have as many cells as the header. Errors name the file and
// the line.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_of_row; // 1-based line number of each row in the file, for messages

  // Index of a header column; -1 if absent.
  int find(const std::string& name) const;
  // Index of a header column; throws naming the file and column when absent.
  int require(const std::string& name) const;
  // Cell parsed as a number; throws naming file, line and column when it is not one.
  double number(std::size_t row, int column) const;
  // Whole column as numbers.
  std::vector<double> numbers(int column) const;
};

CsvTable read_csv(const std::string& path);

} // namespace rl::render
