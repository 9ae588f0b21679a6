// history.csv: one row per record, the ledger, the walls and the probes' columns. Rows are
// flushed as they are written so a run that stops early keeps what it recorded.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace rl {

class Simulation;
class Probe;

class HistoryWriter {
public:
  HistoryWriter(const std::string& path, const Simulation& sim, const std::vector<Probe*>& probes);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  void write(const Simulation& sim);
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }

private:
  std::FILE* f_ = nullptr;
  std::vector<Probe*> probes_;
  std::vector<std::string> columns_;
  std::vector<double> row_;
  std::size_t rows_ = 0;
};

} // namespace rl
