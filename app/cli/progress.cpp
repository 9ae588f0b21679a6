#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace rl::cli {

Progress::Progress(bool enabled)
    : enabled_(enabled && isatty(fileno(stderr))), t0_(std::chrono::steady_clock::now()),
      last_(t0_) {}

void Progress::update(double fraction, const std::string& status) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (fraction < 1 && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - t0_).count();
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  constexpr int width = 30;
  const int filled = int(fraction * width + 0.5);
  std::string bar(std::size_t(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r[%s] %5.1f%%  %s  elapsed %.0f s  ETA %.0f s   ", bar.c_str(),
               100 * fraction, status.c_str(), elapsed, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

} // namespace rl::cli
