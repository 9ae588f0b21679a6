// Rigid clumps: rigid bodies made of member spheres (thesis ch. IV, the reconstructed block as a
// clump). Members are ordinary particles for the contact search and laws; the clump stage sums
// their forces into the body, integrates the body (translation leapfrog, angular momentum
// leapfrog with a midpoint orientation update) and places the members again. The body's mass and
// inertia are its own (e.g. from the spherical-harmonic surface), not the sum of the spheres.
#pragma once

#include "core/quat.hpp"
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace rl {

struct Clumps {
  std::vector<Vec3> pos;         // centre of mass, m
  std::vector<Vec3> vel;         // m/s, at t - dt/2 between steps (leapfrog)
  std::vector<Vec3> ang_mom;     // angular momentum about the centre of mass, world frame, t - dt/2
  std::vector<Quat> orientation; // body -> world
  std::vector<double> mass;      // kg
  std::vector<Vec3> inertia;     // principal moments in the body frame, kg m^2
  std::vector<Vec3> force,
      torque; // resultants of the last step (contacts on members + gravity + damping)
  std::vector<std::uint32_t> first, members; // members of clump c: members[first[c] .. first[c+1])
  std::vector<Vec3> offset; // member centre in the body frame, one per members[] entry

  std::size_t size() const { return pos.size(); }
  // Angular velocity in the world frame for angular momentum L and orientation q.
  Vec3 omega(std::size_t c, const Vec3& L) const;
  Vec3 omega(std::size_t c) const { return omega(c, ang_mom[c]); }
};

} // namespace rl
