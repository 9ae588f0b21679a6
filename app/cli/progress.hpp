// A progress bar with ETA on a terminal; silent when stderr is not a terminal (pipes, CI).
#pragma once

#include <chrono>
#include <string>

namespace rl::cli {

class Progress {
public:
  explicit Progress(bool enabled);
  void update(double fraction, const std::string& status);
  void finish();

private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point t0_;
  std::chrono::steady_clock::time_point last_;
};

} // namespace rl::cli
