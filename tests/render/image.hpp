// PNG pixels for assertions (read back through VTK's PNG reader, as a viewer would).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace rl::render::test {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> data;           // row 0 = top (as the picture is viewed)
  std::array<int, 3> at(int x, int y) const; // x right, y down from the top
  // Pixels in [x0,x1)×[y0,y1) for which pred(r,g,b) holds.
  int count(int x0, int y0, int x1, int y1, const std::function<bool(int, int, int)>& pred) const;
};

Image load_png(const std::string& path);

// Colour classes robust to shading: which channel dominates, and by how much.
inline bool is_white(int r, int g, int b) {
  return r > 245 && g > 245 && b > 245;
}
inline bool is_reddish(int r, int g, int b) {
  return r > 120 && r > 2 * g && r > 2 * b;
}
inline bool is_blueish(int r, int g, int b) {
  return b > 110 && b > 1.6 * r && b > 1.3 * g;
}
inline bool is_orangeish(int r, int g, int b) {
  return r > 150 && g > 70 && g < 0.8 * r && b < 0.35 * r;
}
inline bool is_tealish(int r, int g, int b) {
  return g > 90 && b > 90 && r < 0.4 * g;
}

} // namespace rl::render::test
