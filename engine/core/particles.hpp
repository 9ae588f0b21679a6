// Particle state as flat arrays (structure of arrays). Index = slot in the arrays; `id` is the
// user-facing identity that survives any reordering.
#pragma once

#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace rl {

enum ParticleFlag : std::uint8_t {
  kFixedTranslation = 1, // position prescribed (velocity kept constant, forces ignored)
  kFixedRotation = 2,    // angular velocity kept constant
  kClumpMember = 4,      // moved by its rigid clump (body/clumps.hpp)
};

struct Particles {
  // Kinematics. Velocities live at half steps (leapfrog): vel[i] = v(t - dt/2) between steps.
  std::vector<Vec3> pos, vel, omega;
  // Resultants of the current step (contacts + walls; gravity is applied in the integrator).
  std::vector<Vec3> force, torque;
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia;
  std::vector<std::int32_t> material;
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> flags;
  std::vector<Vec3> ref_pos; // reference positions for displacement fields

  std::size_t size() const { return pos.size(); }

  // Adds a sphere (dim 3) or a disc of unit thickness (dim 2). Mass and inertia from density.
  std::size_t add(const Vec3& x, double r, double density, std::int32_t mat, int dim,
                  const Vec3& v = {}, const Vec3& w = {}, std::uint8_t flag = 0);
  void reserve(std::size_t n);
};

} // namespace rl
