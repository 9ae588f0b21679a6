// Small 2D disc scenes for the fluid network tests: rigid (fixed) discs joined by unbreakable
// bonds, so the contact graph is exactly the bonds given and the geometry does not move unless a
// test prescribes a velocity.
#pragma once

#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"
#include "fluid/fluid_network.hpp"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace rl::fluid_test {

constexpr std::uint8_t kFixed = kFixedTranslation | kFixedRotation;

inline Scene disc_scene(double dt) {
  Scene s;
  s.options.dim = 2;
  s.options.gravity = {};
  s.options.time_step = dt;
  s.options.threads = 1; // small scenes: no OpenMP barriers (a determinism test sets 2)
  Material m;
  m.name = "rock";
  m.kn = 1e8;
  m.ks = 5e7;
  s.materials.push_back(m);
  BondParams strong;
  strong.name = "strong";
  strong.kn = 1e8;
  strong.ks = 5e7;
  strong.phi_nt = strong.phi_s = 1e30;
  s.bond_groups.push_back(strong);
  BondParams weak = strong;
  weak.name = "weak";
  weak.phi_nt = 1.0; // N: breaks under the first pull
  weak.phi_s = 1.0;
  s.bond_groups.push_back(weak);
  return s;
}

inline std::uint8_t contact_bond() {
  return std::uint8_t(bond_model_index("contact_bond"));
}

// Binds pairs (indices) with the strong group (or the given one).
inline void bond_pairs(Simulation& sim, const std::vector<std::pair<int, int>>& pairs,
                       std::uint16_t group = 0) {
  for (auto [a, b] : pairs)
    sim.add_bond(std::uint32_t(a), std::uint32_t(b), contact_bond(), group);
}

// A square lattice of nx x ny fixed discs of radius s/2, spacing s, corner at the origin, bonded
// to their four neighbours; `skip(i, j)` leaves a site empty. Particle index = j * nx + i for the
// sites present, in order.
template <class Skip>
Simulation lattice(int nx, int ny, double s, double dt, Skip skip, std::uint8_t flags = kFixed) {
  Scene sc = disc_scene(dt);
  std::vector<int> index(std::size_t(nx * ny), -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (!skip(i, j))
        index[std::size_t(j * nx + i)] =
            int(sc.particles.add({i * s, j * s, 0}, 0.5 * s, 2650, 0, 2, {}, {}, flags));
  Simulation sim(std::move(sc));
  std::vector<std::pair<int, int>> pairs;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = index[std::size_t(j * nx + i)];
      if (a < 0) continue;
      if (i + 1 < nx && index[std::size_t(j * nx + i + 1)] >= 0)
        pairs.push_back({a, index[std::size_t(j * nx + i + 1)]});
      if (j + 1 < ny && index[std::size_t((j + 1) * nx + i)] >= 0)
        pairs.push_back({a, index[std::size_t((j + 1) * nx + i)]});
    }
  bond_pairs(sim, pairs);
  return sim;
}

inline Simulation lattice(int nx, int ny, double s, double dt) {
  return lattice(nx, ny, s, dt, [](int, int) { return false; });
}

// Centroid of domain d's polygon.
inline Vec3 domain_centroid(const Simulation& sim, const FluidNetwork& net, std::size_t d) {
  Vec3 c{};
  const auto& first = net.domain_corners();
  for (std::uint32_t k = first[d]; k < first[d + 1]; ++k)
    c += sim.particles().pos[net.corner_vertex()[k]];
  return c / double(first[d + 1] - first[d]);
}

} // namespace rl::fluid_test
