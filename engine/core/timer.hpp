// A scope timer that adds its lifetime (seconds) to a counter: the per-stage cost breakdown.
#pragma once

#include <chrono>

namespace rl {

struct StageTimer {
  double& sink;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  explicit StageTimer(double& s) : sink(s) {}
  ~StageTimer() {
    sink += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

} // namespace rl
