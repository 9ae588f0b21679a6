// cracks.csv (docs/OUTPUTS.md): every broken bond, appended as the run goes.
#pragma once

#include <cstdio>
#include <string>

namespace rl {

class Simulation;

class CrackWriter {
public:
  explicit CrackWriter(const std::string& path);
  ~CrackWriter();
  CrackWriter(const CrackWriter&) = delete;
  CrackWriter& operator=(const CrackWriter&) = delete;
  // Appends the cracks the simulation recorded since the last call.
  void flush(const Simulation& sim);

private:
  std::FILE* f_ = nullptr;
  std::size_t written_ = 0;
};

} // namespace rl
