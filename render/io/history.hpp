// history.csv (docs/OUTPUTS.md): column choice by name for titles and plots.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/io/csv.hpp"

namespace rl::render {

struct History {
  CsvTable table;
  std::vector<double> time; // the `time` column

  // First column whose name contains `needle` (case-insensitive), skipping `step`, `time` and
  // energy columns (is_energy_column: the ledger's `strain` is strain energy, not a strain).
  int column_containing(const std::string& needle) const;
  // All such columns.
  std::vector<int> columns_containing(const std::string& needle) const;
  // Linear interpolation of a column at time t (clamped to the recorded span).
  double at(int column, double t) const;
};

// The engine's energy-ledger columns (J) and any `*_energy` column.
bool is_energy_column(const std::string& name);

// Missing file → std::nullopt; malformed → throws naming file, line and column.
std::optional<History> read_history(const std::string& path);

// "ε = 0.451 %, σ = 85.2 MPa" for the first *strain* and *stress* columns at time t; empty when
// neither exists. Strains are shown in percent, stresses in MPa (SI values in the file).
std::string state_annotation(const History& h, double t);

} // namespace rl::render
