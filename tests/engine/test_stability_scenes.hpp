// Scenes shared by the stability stress tests (test_stability.cpp, fast;
// test_stability_extended.cpp, label `extended`). Each is built in code, seeded, and small enough
// to reason about.
#pragma once

#include "bond/bond_registry.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

namespace rl::stab {

// A simple-cubic pack of side^3 spheres of radius r, lattice spacing 2r(1 - eps) (every lattice
// neighbour overlaps by 2 eps r), inside six plane walls that each overlap the outer layer by
// wall_eps r (default eps). No gravity, no damping. Random velocities of amplitude v_amp (seeded).
// With v_amp small against the overlaps no contact ever opens and the system is linear: an undamped
// elastic pack.
inline Scene cubic_pack(int side, double r, double eps, double kn, double ks, double mu,
                        double v_amp, double wall_eps = -1, std::uint64_t seed = 1) {
  if (wall_eps < 0) wall_eps = eps;
  Scene s;
  Material m;
  m.name = "grain";
  m.density = 2650;
  m.kn = kn;
  m.ks = ks;
  m.friction = mu;
  s.materials.push_back(m);
  s.options.gravity = {};
  const double d = 2 * r * (1 - eps);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        s.particles.add({x * d + r, y * d + r, z * d + r}, r, m.density, 0, 3,
                        {v_amp * U(rng), v_amp * U(rng), v_amp * U(rng)},
                        {v_amp / r * U(rng), v_amp / r * U(rng), v_amp / r * U(rng)});
  const double L = (side - 1) * d + 2 * r;
  for (int ax = 0; ax < 3; ++ax)
    for (int hi = 0; hi < 2; ++hi) {
      Wall w;
      w.name = std::string("box_") + "xyz"[ax] + (hi ? "max" : "min");
      w.point = {};
      w.point[ax] = hi ? L - wall_eps * r : wall_eps * r;
      w.normal = {};
      w.normal[ax] = hi ? -1 : 1;
      w.area = L * L;
      w.contact.kn = kn;
      w.contact.ks = ks;
      w.contact.mu = mu;
      s.walls.push_back(w);
    }
  return s;
}

// Undamped energy record of a run: the ledger total (E_k + E_s + dissipated - wall work) sampled
// every `every` steps; deviations are relative to the largest kinetic energy seen.
struct EnergyTrace {
  double e0 = 0, ke_max = 0, max_dev = 0, max_dev_first_half = 0, max_dev_second_half = 0;
  double final_dev = 0;
  bool finite = true;
};

inline EnergyTrace run_energy(Simulation& sim, std::uint64_t steps, std::uint64_t every) {
  EnergyTrace t;
  sim.step();
  t.e0 = sim.ledger().total();
  std::vector<double> dev;
  for (std::uint64_t k = 1; k < steps; k += every) {
    sim.run_steps(every);
    const Ledger L = sim.ledger();
    if (!std::isfinite(L.total())) t.finite = false;
    t.ke_max = std::max(t.ke_max, L.kinetic());
    dev.push_back(L.total() - t.e0);
  }
  for (std::size_t k = 0; k < dev.size(); ++k) {
    const double a = std::abs(dev[k]) / t.ke_max;
    t.max_dev = std::max(t.max_dev, a);
    (2 * k < dev.size() ? t.max_dev_first_half : t.max_dev_second_half) =
        std::max(2 * k < dev.size() ? t.max_dev_first_half : t.max_dev_second_half, a);
  }
  t.final_dev = dev.empty() ? 0 : dev.back() / t.ke_max;
  return t;
}

inline bool all_finite(const Simulation& sim) {
  const auto& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!finite(P.pos[i]) || !finite(P.vel[i]) || !finite(P.omega[i])) return false;
  return true;
}

inline bool bit_identical(const Simulation& a, const Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  return pa.size() == pb.size() &&
         0 == std::memcmp(pa.pos.data(), pb.pos.data(), pa.pos.size() * sizeof(Vec3)) &&
         0 == std::memcmp(pa.vel.data(), pb.vel.data(), pa.vel.size() * sizeof(Vec3)) &&
         0 == std::memcmp(pa.omega.data(), pb.omega.data(), pa.omega.size() * sizeof(Vec3)) &&
         a.ledger().total() == b.ledger().total();
}

// Largest overlap between two particles of the current contact list, over the smaller radius.
inline double max_overlap_ratio(const Simulation& sim) {
  const auto& P = sim.particles();
  const auto& C = sim.contacts();
  double worst = 0;
  for (std::size_t p = 0; p < C.size(); ++p) {
    const auto i = C.i[p], j = C.j[p];
    const double ov = P.radius[i] + P.radius[j] - norm(P.pos[j] - P.pos[i]);
    worst = std::max(worst, ov / std::min(P.radius[i], P.radius[j]));
  }
  return worst;
}

} // namespace rl::stab
