// Blocks shared by the rockfall tests (plane bed and terrain); each test sets its own drop.
#pragma once

#include "lab/rockfall.hpp"

#include <cmath>

namespace rl::rockfall_test {

// A 0.1 m sphere (A06-sized) on Table 3 smooth-bedrock stiffness, one impact.
inline RockfallSpec sphere_spec(double beta_n, double beta_s, double mu) {
  RockfallSpec s;
  RockfallBlock b;
  b.kind = RockfallBlockKind::Clump;
  b.volume = 0.099 * 0.099 * 0.099;
  const double r = std::cbrt(3 * b.volume / (4 * M_PI));
  b.spheres = {{Vec3{}, r}};
  b.inertia_per_density = Vec3{1, 1, 1} * (0.4 * b.volume * r * r);
  s.block = equivalent_sphere(b);
  s.bedrock.kn = 4.6e8;
  s.bedrock.ks = 1.0e8;
  s.bedrock.mu = mu;
  s.bedrock.beta_n = beta_n;
  s.bedrock.beta_s = beta_s;
  s.max_impacts = 1;
  return s;
}

// A rough two-lobed clump with friction and damping (Table 3 smooth bedrock, alpha_n 0.09,
// alpha_s 0.14): the block that rotates at impact.
inline RockfallSpec lobed_block(int threads) {
  RockfallSpec s;
  RockfallBlock& b = s.block;
  b.kind = RockfallBlockKind::Clump;
  b.spheres = {{{-0.025, 0, 0}, 0.035}, {{0.03, 0.004, 0.002}, 0.03}, {{0, 0.02, -0.01}, 0.025}};
  b.volume = 0.099 * 0.099 * 0.099 * 0.6;
  b.inertia_per_density = Vec3{0.4, 0.9, 1.0} * (b.volume * 0.04 * 0.04);
  s.orientation = normalized(Quat{0.95, 0.1, 0.2, 0.05});
  s.bedrock.kn = 4.6e8;
  s.bedrock.ks = 1.0e8;
  s.bedrock.mu = 0.6;
  s.bedrock.beta_n = 0.09;
  s.bedrock.beta_s = 0.14;
  s.threads = threads;
  return s;
}

} // namespace rl::rockfall_test
