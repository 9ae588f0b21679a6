// rocklab-terrain: writes the synthetic slope of geometry/terrain.hpp (samples/terrain).
//   rocklab-terrain OUT.ply|OUT.stl [--seed N] [--slope DEG] [--nx N] [--ny N]
//                   [--roughness M] [--wavelength M] [--hurst H] [--octaves N]
//                   [--slope-length M] [--apron M] [--width M]
// The defaults give samples/terrain/slope35.ply (10,000 triangles).
#include "geometry/terrain.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  rl::geom::SyntheticSlopeOptions o;
  std::string out;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    auto val = [&]() -> double {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "rocklab-terrain: %s needs a value\n", k.c_str());
        std::exit(2);
      }
      return std::strtod(argv[++a], nullptr);
    };
    if (k == "--seed")
      o.seed = std::uint64_t(val());
    else if (k == "--slope")
      o.slope_deg = val();
    else if (k == "--nx")
      o.nx = int(val());
    else if (k == "--ny")
      o.ny = int(val());
    else if (k == "--roughness")
      o.roughness = val();
    else if (k == "--wavelength")
      o.wavelength = val();
    else if (k == "--hurst")
      o.hurst = val();
    else if (k == "--octaves")
      o.octaves = int(val());
    else if (k == "--slope-length")
      o.slope_length = val();
    else if (k == "--apron")
      o.apron_length = val();
    else if (k == "--width")
      o.width = val();
    else if (!k.empty() && k[0] != '-' && out.empty())
      out = k;
    else {
      std::fprintf(stderr, "usage: rocklab-terrain OUT.ply|OUT.stl [--seed N] [--slope DEG] "
                           "[--nx N] [--ny N] [--roughness M] [--wavelength M] [--hurst H] "
                           "[--octaves N] [--slope-length M] [--apron M] [--width M]\n");
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "rocklab-terrain: give an output file (.ply or .stl)\n");
    return 2;
  }
  try {
    const rl::geom::TriMesh m = rl::geom::synthetic_slope(o);
    rl::geom::write_terrain(m, out);
    std::printf("%s: %zu vertices, %zu triangles (synthetic %.1f deg slope, seed %llu)\n",
                out.c_str(), m.vertices.size(), m.faces.size(), o.slope_deg,
                (unsigned long long)o.seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rocklab-terrain: %s\n", e.what());
    return 1;
  }
  return 0;
}
