#include "core/particles.hpp"

#include <numbers>

namespace rl {

std::size_t Particles::add(const Vec3& x, double r, double density, std::int32_t mat, int dim,
                           const Vec3& v, const Vec3& w, std::uint8_t flag) {
  // dim 3: sphere, m = 4/3 pi r^3 rho, I = 2/5 m r^2.
  // dim 2: disc of unit thickness (1 m), m = pi r^2 rho, I = 1/2 m r^2.
  const double m = dim == 2 ? std::numbers::pi * r * r * density
                            : 4.0 / 3.0 * std::numbers::pi * r * r * r * density;
  const double I = (dim == 2 ? 0.5 : 0.4) * m * r * r;
  const std::size_t i = size();
  pos.push_back(x);
  vel.push_back(v);
  omega.push_back(w);
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inertia.push_back(I);
  inv_inertia.push_back(1.0 / I);
  material.push_back(mat);
  id.push_back(static_cast<std::int64_t>(i));
  flags.push_back(flag);
  ref_pos.push_back(x);
  return i;
}

void Particles::reserve(std::size_t n) {
  for (auto* a : {&pos, &vel, &omega, &force, &torque, &ref_pos})
    a->reserve(n);
  for (auto* a : {&radius, &mass, &inv_mass, &inertia, &inv_inertia})
    a->reserve(n);
  material.reserve(n);
  id.reserve(n);
  flags.reserve(n);
}

} // namespace rl
