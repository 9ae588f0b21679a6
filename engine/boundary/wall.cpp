#include "boundary/wall.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rl {

double Wall::stress_area() const {
  switch (shape) {
  case WallShape::Plane:
    return area;
  case WallShape::Rectangle:
    return area > 0 ? area : 4 * half_u * half_v;
  case WallShape::Cylinder:
    return area > 0 ? area : 2 * std::numbers::pi * radius * 2 * half_length;
  }
  return 0;
}

// Signed distance from the centre to the wall surface along the contact normal.
static double centre_distance(const Wall& w, const Vec3& x, Vec3& n) {
  switch (w.shape) {
  case WallShape::Plane:
    n = w.normal;
    return dot(x - w.point, w.normal);
  case WallShape::Rectangle: {
    const Vec3 d = x - w.point;
    const double a = std::clamp(dot(d, w.u), -w.half_u, w.half_u);
    const double b = std::clamp(dot(d, w.v), -w.half_v, w.half_v);
    const double h = dot(d, w.normal);
    if (h < 0) { // behind the rectangle: no contact from the back side
      n = w.normal;
      return h;
    }
    const Vec3 closest = w.point + w.u * a + w.v * b;
    const Vec3 c = x - closest;
    const double dist = norm(c);
    n = dist > 0 ? c / dist : w.normal;
    return dist;
  }
  case WallShape::Cylinder: {
    const Vec3 d = x - w.point;
    const double axial = dot(d, w.normal);
    const Vec3 radial = d - w.normal * axial;
    const double rho = norm(radial);
    if (w.half_length > 0 && std::abs(axial) > w.half_length) {
      n = w.normal;
      return 1e300; // beyond the ends: no contact
    }
    n = rho > 0 ? -radial / rho : w.u; // inward normal
    return w.radius - rho;
  }
  }
  return 1e300;
}

bool wall_contact(const Wall& w, const Vec3& x, double r, Vec3& n, double& overlap) {
  const double d = centre_distance(w, x, n);
  overlap = r - d;
  return overlap > 0 && d > -r; // a centre behind the wall by more than r is not a contact
}

double wall_gap(const Wall& w, const Vec3& x, double r) {
  Vec3 n;
  const double d = centre_distance(w, x, n);
  return d - r;
}

} // namespace rl
