#include "body/clumps.hpp"

namespace rl {

Vec3 Clumps::omega(std::size_t c, const Vec3& L) const {
  const Quat& q = orientation[c];
  const Vec3 Lb = rotate_inverse(q, L);
  const Vec3 I = inertia[c];
  return rotate(q, {Lb.x / I.x, Lb.y / I.y, Lb.z / I.z});
}

} // namespace rl
