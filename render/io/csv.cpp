#include "render/io/csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rl::render {
namespace {

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    // Trim spaces and a trailing CR (files written on Windows stay readable).
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

} // namespace

int CsvTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvTable::require(const std::string& name) const {
  const int c = find(name);
  if (c < 0) throw std::runtime_error(path + ": missing column '" + name + "' in the header");
  return c;
}

double CsvTable::number(std::size_t row, int column) const {
  const std::string& s = rows.at(row).at(static_cast<std::size_t>(column));
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    // from_chars does not accept "inf"/"nan" spelled by some writers; strtod does.
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
      throw std::runtime_error(path + ":" + std::to_string(line_of_row.at(row)) + ": column '" +
                               header.at(static_cast<std::size_t>(column)) + "': '" + s +
                               "' is not a number");
  }
  return v;
}

std::vector<double> CsvTable::numbers(int column) const {
  std::vector<double> out(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out[r] = number(r, column);
  return out;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CsvTable t;
  t.path = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    if (t.header.empty()) {
      t.header = split_line(line);
      continue;
    }
    auto cells = split_line(line);
    // A short last line without its newline is a row the engine is still writing (frames are
    // rendered while the run appends to cracks.csv/history.csv): not yet part of the file.
    if (cells.size() < t.header.size() && in.eof()) break;
    if (cells.size() != t.header.size())
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " +
                               std::to_string(cells.size()) + " cells, header has " +
                               std::to_string(t.header.size()));
    t.rows.push_back(std::move(cells));
    t.line_of_row.push_back(lineno);
  }
  if (t.header.empty()) throw std::runtime_error(path + ": empty file, no header");
  return t;
}

} // namespace rl::render
