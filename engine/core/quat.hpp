// Unit quaternions for rigid-body orientation (body frame -> world frame).
#pragma once

#include "core/vec3.hpp"

#include <cmath>

namespace rl {

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

inline Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quat normalized(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

// Rotation by the vector `phi` (axis * angle).
inline Quat quat_from_rotation_vector(const Vec3& phi) {
  const double a = norm(phi);
  if (a < 1e-300) return {};
  const double s = std::sin(0.5 * a) / a;
  return {std::cos(0.5 * a), phi.x * s, phi.y * s, phi.z * s};
}

// v' = q v q*
inline Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = cross(u, v) * 2.0;
  return v + t * q.w + cross(u, t);
}

inline Vec3 rotate_inverse(const Quat& q, const Vec3& v) {
  return rotate(Quat{q.w, -q.x, -q.y, -q.z}, v);
}

} // namespace rl
