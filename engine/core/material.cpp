#include "core/material.hpp"

#include <algorithm>

namespace rl {

ContactParams combine(const Material& a, const Material& b, std::uint8_t model) {
  auto series = [](double x, double y) { return x + y > 0 ? 2 * x * y / (x + y) : 0.0; };
  ContactParams p;
  p.kn = series(a.kn, b.kn);
  p.ks = series(a.ks, b.ks);
  p.mu = std::min(a.friction, b.friction);
  p.beta_n = 0.5 * (a.damping_normal + b.damping_normal);
  p.beta_s = 0.5 * (a.damping_shear + b.damping_shear);
  p.model = model;
  return p;
}

} // namespace rl
