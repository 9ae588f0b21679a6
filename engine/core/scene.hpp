// A scene: everything a run starts from. Built by app/scenario from a TOML file or by a lab
// builder; the Simulation takes it over.
#pragma once

#include "body/clumps.hpp"
#include "bond/bond.hpp"
#include "boundary/mesh_wall.hpp"
#include "boundary/wall.hpp"
#include "core/material.hpp"
#include "core/particles.hpp"

#include <vector>

namespace rl {

struct SceneOptions {
  int dim = 3;               // 3: spheres; 2: discs of unit thickness in the x-y plane
  Vec3 gravity{0, 0, -9.81}; // m/s^2
  double local_damping = 0;  // PFC local non-viscous damping alpha (F_d = -alpha |F| sign v)
  double background_damping =
      0;                // 1/s: viscous drag F = -gamma m v, T = -gamma I w (also stops free spin)
  double time_step = 0; // s; 0: safety_factor x critical
  double safety_factor = 0.3; // of the critical step (see timestep.hpp)
  double skin = 0;            // Verlet skin, m; 0: 0.2 x the smallest radius... (see Simulation)
  double max_overlap_ratio = 0.5; // overlap / smaller radius above which the run is stopped
  // Mass the dashpots of a clump member see (Eqs. 8-9 with damping ratios): false, the body's
  // mass (a rigid block); true, the member's own share of it (body mass x r^3 / sum r^3) — the
  // convention of a block of bonded balls that each carry their own mass, as ch. IV Table 3's
  // damping ratios were calibrated with (docs/ROCKFALL.md).
  bool dashpot_member_mass = false;
  // Deactivation: skip what the scene doesn't need (engine/core/deactivation.cpp).
  // sleep_speed > 0: a body (a free particle or a clump) whose speed |v| and rim speed |w| r stay
  // below sleep_speed for sleep_time, together with every body it touches or is bonded to (its
  // island), is put to sleep: velocities zeroed, its contacts, bonds and integration skipped
  // until an awake body touches it or a wall it touches starts moving.
  double sleep_speed = 0;   // m/s; 0: bodies never sleep
  double sleep_time = 0.05; // s
  // A body whose centre leaves the box [domain_min, domain_max] is taken out of the run: frozen
  // where it left, its kinetic energy booked as deactivated, reported (Simulation::exits()).
  // No domain while domain_min == domain_max.
  Vec3 domain_min{}, domain_max{};
  bool has_domain() const {
    return domain_min.x < domain_max.x && domain_min.y < domain_max.y &&
           (dim == 2 || domain_min.z < domain_max.z);
  }
  int threads = 0; // OpenMP threads; 0: the runtime's default
  // The energy ledger (ch. IV Eqs. 4-9): every contact's and bond's strain energy, dashpot and
  // slip dissipation, local damping and wall work summed every step. Off (false) when nothing the
  // run writes asks for energy: none of it is computed, the forces and motion are the same bit for
  // bit, and Simulation::ledger() refuses (kinetic_energy() still works). Skip what a scene
  // doesn't need: the bench cases and `[output] energy = false` scenarios run without it.
  bool energy = true;
};

struct Scene {
  SceneOptions options;
  std::vector<Material> materials;
  Particles particles;
  std::vector<Wall> walls;
  std::vector<MeshWall> meshes;        // static triangle-mesh walls (terrain); none: no mesh stage
  std::vector<BondParams> bond_groups; // parameter groups the bonds refer to
  BondList bonds;                      // bonds present at the start (e.g. a loaded specimen)
  Clumps clumps;                       // rigid bodies; their members are flagged particles
};

} // namespace rl
