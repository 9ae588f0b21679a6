#include "body/clump_builder.hpp"

#include "core/error.hpp"

#include <algorithm>

namespace rl {

std::size_t add_clump(Scene& s, const std::vector<ClumpMember>& members, double mass, const Vec3& I,
                      const Vec3& x, const Quat& q0, std::int32_t material, const Vec3& v,
                      const Vec3& w) {
  if (members.empty()) throw SceneError("a clump needs at least one member sphere");
  if (!(mass > 0) || !(I.x > 0 && I.y > 0 && I.z > 0))
    throw SceneError("a clump needs a positive mass and positive principal moments of inertia");
  if (material < 0 || std::size_t(material) >= s.materials.size())
    throw SceneError("clump: unknown material");
  Clumps& C = s.clumps;
  const Quat q = normalized(q0);
  if (C.first.empty()) C.first.push_back(0);
  const std::size_t c = C.size();
  C.pos.push_back(x);
  C.vel.push_back(v);
  C.orientation.push_back(q);
  C.mass.push_back(mass);
  C.inertia.push_back(I);
  // L = I_world w
  const Vec3 wb = rotate_inverse(q, w);
  C.ang_mom.push_back(rotate(q, {I.x * wb.x, I.y * wb.y, I.z * wb.z}));
  C.force.push_back({});
  C.torque.push_back({});
  const double imin = std::min({I.x, I.y, I.z});
  for (const auto& m : members) {
    if (!(m.radius > 0)) throw SceneError("clump member: radius must be > 0");
    const Vec3 r = rotate(q, m.offset);
    const std::size_t p =
        s.particles.add(x + r, m.radius, s.materials[std::size_t(material)].density, material, 3,
                        v + cross(w, r), w, kClumpMember);
    // Contacts see the body's mass (reduced mass, dashpots); the member's own integration is
    // replaced by the body's.
    s.particles.mass[p] = mass;
    s.particles.inv_mass[p] = 1 / mass;
    s.particles.inertia[p] = imin;
    s.particles.inv_inertia[p] = 1 / imin;
    C.members.push_back(std::uint32_t(p));
    C.offset.push_back(m.offset);
  }
  C.first.push_back(std::uint32_t(C.members.size()));
  return c;
}

} // namespace rl
