#include "cli/bench_cases.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace rl::cli {

BenchCase granular_dense(std::size_t n, bool quick) {
  BenchCase b;
  b.name = "granular-dense-" + std::to_string(n / 1000) + "k";
  b.description = std::to_string(n) + " frictional spheres, FCC pack (coordination ~6), linear contacts, box walls, gravity";
  Scene& s = b.scene;
  Material m;
  m.name = "grain";
  m.density = 2650;
  m.kn = 1e7;
  m.ks = 5e6;
  m.friction = 0.5;
  s.materials.push_back(m);
  s.options.safety_factor = 0.3;
  // FCC lattice: 4 sites per cubic cell of edge a; nearest neighbours at a / sqrt(2) = 2 r.
  // Radii scatter by +-0.05%, so about half of the 12 lattice neighbours touch (coordination
  // ~6, as in a dense random pack) with overlaps small enough for a pack at rest.
  const double r = 1e-3;
  const double a = 2 * r * std::sqrt(2.0);
  const long cells = long(std::ceil(std::cbrt(double(n) / 4.0)));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  const double off[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  s.particles.reserve(n);
  for (long z = 0; z < cells && s.particles.size() < n; ++z)
    for (long y = 0; y < cells && s.particles.size() < n; ++y)
      for (long x = 0; x < cells && s.particles.size() < n; ++x)
        for (int k = 0; k < 4 && s.particles.size() < n; ++k) {
          const Vec3 p{(x + off[k][0]) * a + r, (y + off[k][1]) * a + r, (z + off[k][2]) * a + r};
          const double rad = r * (1 + 5e-4 * U(rng));
          s.particles.add(p, rad, m.density, 0, 3, {1e-4 * U(rng), 1e-4 * U(rng), 1e-4 * U(rng)});
        }
  const double L = cells * a + r;
  for (int ax = 0; ax < 3; ++ax)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.name = std::string("box_") + "xyz"[ax] + (side ? "max" : "min");
      w.point = {};
      if (side) w.point[ax] = L + r;
      w.normal = {};
      w.normal[ax] = side ? -1 : 1;
      w.area = (L + r) * (L + r);
      w.contact.kn = 2e7;
      w.contact.ks = 1e7;
      w.contact.mu = 0.5;
      s.walls.push_back(w);
    }
  b.warmup_steps = quick ? 50 : 200;
  b.steps = quick ? 300 : 2000;
  return b;
}

std::vector<std::string> bench_case_names() { return {"granular-dense-20k", "granular-dense-5k", "granular-dense-80k"}; }

BenchCase make_bench_case(const std::string& name, bool quick) {
  if (name == "granular-dense-20k") return granular_dense(20000, quick);
  if (name == "granular-dense-5k") return granular_dense(5000, quick);
  if (name == "granular-dense-80k") return granular_dense(80000, quick);
  std::string known;
  for (const auto& n : bench_case_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error("unknown bench case '" + name + "' (known: " + known + ")");
}

} // namespace rl::cli
