// Adds a rigid clump to a scene: its member spheres become particles flagged kClumpMember.
#pragma once

#include "core/scene.hpp"

#include <vector>

namespace rl {

struct ClumpMember {
  Vec3 offset; // centre in the body frame (principal axes, origin at the centre of mass), m
  double radius;
};

// mass and principal inertia are the body's own (e.g. the SH surface times density).
std::size_t add_clump(Scene& scene, const std::vector<ClumpMember>& members, double mass,
                      const Vec3& inertia, const Vec3& position, const Quat& orientation,
                      std::int32_t material, const Vec3& velocity = {},
                      const Vec3& angular_velocity = {});

} // namespace rl
