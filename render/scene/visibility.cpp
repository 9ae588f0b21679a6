#include "render/scene/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rl::render {
namespace {
constexpr float kMargin = 0.25f; // pixels: projection round-off between this pass and GL
} // namespace

double point_diameter_px(double r, double ppu) {
  return 0.5 * std::max(2.0, std::round(4.0 * r * ppu));
}

std::vector<char> visible_spheres(const std::vector<double>& xyz, const std::vector<double>& r,
                                  const ViewMapping& v) {
  const std::size_t n = r.size();
  std::vector<char> vis(n, 0);
  const int W = v.width, H = v.height;
  if (W <= 0 || H <= 0 || n == 0) return vis;
  const double ppu = v.pixels_per_unit();
  const auto& B = v.basis;
  // Screen position (pixels, y up like GL) and depth (world units along the view direction).
  std::vector<float> sx(n), sy(n), sd(n), sr(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d[3] = {xyz[3 * i] - v.focal[0], xyz[3 * i + 1] - v.focal[1],
                         xyz[3 * i + 2] - v.focal[2]};
    sx[i] = static_cast<float>(0.5 * W +
                               ppu * (d[0] * B.right[0] + d[1] * B.right[1] + d[2] * B.right[2]));
    sy[i] = static_cast<float>(0.5 * H + ppu * (d[0] * B.up[0] + d[1] * B.up[1] + d[2] * B.up[2]));
    sd[i] = static_cast<float>(d[0] * B.dir[0] + d[1] * B.dir[1] + d[2] * B.dir[2]);
    sr[i] = static_cast<float>(0.5 * point_diameter_px(r[i], ppu));
  }
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> zbuf(static_cast<std::size_t>(W) * H, inf);
  const float inv_ppu = static_cast<float>(1.0 / ppu);

  // Pass 1: front-surface depth of the shrunk discs (pixel centres at +0.5).
  for (std::size_t i = 0; i < n; ++i) {
    const float R = sr[i] - kMargin;
    if (R <= 0.5f) continue; // too small to hide anything reliably
    const int x0 = std::max(0, static_cast<int>(std::floor(sx[i] - R)));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(sx[i] + R)));
    const int y0 = std::max(0, static_cast<int>(std::floor(sy[i] - R)));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(sy[i] + R)));
    // Depth of the sphere surface at pixel distance² q: z = d - sqrt(rw² - q / ppu²).
    const float R2 = R * R, rw = sr[i] * inv_ppu, rw2 = rw * rw, k = inv_ppu * inv_ppu;
    for (int y = y0; y <= y1; ++y) {
      const float dy = y + 0.5f - sy[i];
      float* row = &zbuf[static_cast<std::size_t>(y) * W];
      for (int x = x0; x <= x1; ++x) {
        const float dx = x + 0.5f - sx[i];
        const float q = dx * dx + dy * dy;
        if (q > R2) continue;
        const float z = sd[i] - std::sqrt(rw2 - q * k);
        if (z < row[x]) row[x] = z;
      }
    }
  }
  // Pass 2: a sphere is kept when its grown disc reaches a pixel where it is at least as near as
  // the nearest shrunk occluder.
  for (std::size_t i = 0; i < n; ++i) {
    const float R = sr[i] + kMargin;
    const int x0 = std::max(0, static_cast<int>(std::floor(sx[i] - R)));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(sx[i] + R)));
    const int y0 = std::max(0, static_cast<int>(std::floor(sy[i] - R)));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(sy[i] + R)));
    if (x0 > x1 || y0 > y1) continue; // off screen
    const float R2 = R * R, rw = sr[i] * inv_ppu, rw2 = rw * rw, k = inv_ppu * inv_ppu;
    bool seen = false;
    for (int y = y0; y <= y1 && !seen; ++y) {
      const float dy = y + 0.5f - sy[i];
      const float* row = &zbuf[static_cast<std::size_t>(y) * W];
      for (int x = x0; x <= x1; ++x) {
        const float dx = x + 0.5f - sx[i];
        const float q = dx * dx + dy * dy;
        if (q > R2) continue;
        // Outside the true rim (the grown margin) the nearest point is the rim itself.
        const float z = sd[i] - std::sqrt(std::max(0.0f, rw2 - q * k));
        if (z <= row[x] + 1e-6f * (std::abs(row[x]) + rw)) {
          seen = true;
          break;
        }
      }
    }
    vis[i] = seen ? 1 : 0;
  }
  return vis;
}

} // namespace rl::render
