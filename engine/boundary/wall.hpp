// Rigid walls: infinite planes, finite rectangles and cylinders. A wall moves with a prescribed
// velocity or under a servo that drives it to a target stress (the triaxial lab's platens and
// confining walls). Walls have their own contact stiffness k_n^w, k_s^w.
#pragma once

#include "core/material.hpp"
#include "core/vec3.hpp"

#include <string>

namespace rl {

enum class WallShape { Plane, Rectangle, Cylinder };

struct Servo {
  bool enabled = false;
  double target_stress = 0; // Pa, compression positive
  double gain = 0;          // m/(s Pa); 0: automatic, G = alpha A / (k_n^w N_c dt)
  double alpha = 0.5;       // relaxation factor of the automatic gain (< 1 for stability)
  double max_velocity = 1;  // m/s
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::Plane;
  // Plane/Rectangle: `point` on the plane, `normal` (unit) pointing into the particles' side.
  // Rectangle: in-plane unit axes u, v with half extents. Cylinder: `point` on the axis (its
  // centre), `normal` = the axis direction, `radius`, `half_length` (0: infinite); particles are
  // inside.
  Vec3 point, normal{0, 0, 1}, u{1, 0, 0}, v{0, 1, 0};
  double half_u = 0, half_v = 0;
  double radius = 0, half_length = 0;
  double area = 0; // m^2 for stress of a plane wall (rectangle/cylinder: from their size)

  ContactParams contact; // k_n^w, k_s^w, friction, damping ratios, law

  Vec3 velocity;              // prescribed translation velocity, m/s
  double radial_velocity = 0; // cylinder: dR/dt, m/s
  Servo servo;

  // Measured each step.
  Vec3 force;              // total force the particles exert on the wall, N
  double normal_force = 0; // along the inward normal (cylinder: radial, outward push), N
  int contacts = 0;
  double work = 0; // work done by the wall on the particles so far, J

  double stress_area() const;
  double stress() const { return stress_area() > 0 ? normal_force / stress_area() : 0; }
};

// Closest-point query: for a particle centre x with radius r, returns true if it touches the
// wall, with the unit normal n (from the wall towards the particle) and the overlap.
bool wall_contact(const Wall& w, const Vec3& x, double r, Vec3& n, double& overlap);
// Distance from the particle surface to the wall (negative = overlap); for candidate lists.
double wall_gap(const Wall& w, const Vec3& x, double r);

} // namespace rl
