// Wall geometry and the stress servo.
#include "boundary/wall.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>

using namespace rl;

TEST(Wall, PlaneContactNormalAndOverlap) {
  Wall w;
  w.shape = WallShape::Plane;
  w.point = {0, 0, 1};
  w.normal = {0, 0, 1};
  Vec3 n;
  double ov;
  EXPECT_TRUE(wall_contact(w, {5, 3, 1.008}, 0.01, n, ov));
  EXPECT_NEAR(ov, 0.002, 1e-12);
  EXPECT_DOUBLE_EQ(n.z, 1.0);
  EXPECT_FALSE(wall_contact(w, {0, 0, 1.02}, 0.01, n, ov));
}

TEST(Wall, RectangleEdgeContactPointsFromTheEdge) {
  Wall w;
  w.shape = WallShape::Rectangle;
  w.point = {};
  w.normal = {0, 0, 1};
  w.u = {1, 0, 0};
  w.v = {0, 1, 0};
  w.half_u = w.half_v = 1;
  Vec3 n;
  double ov;
  // Beyond the x edge and slightly above: touches the edge, normal points from the edge.
  ASSERT_TRUE(wall_contact(w, {1.006, 0, 0.006}, 0.01, n, ov));
  EXPECT_NEAR(n.x, n.z, 1e-12);
  EXPECT_NEAR(ov, 0.01 - std::sqrt(2 * 0.006 * 0.006), 1e-12);
  EXPECT_FALSE(wall_contact(w, {1.5, 0, 0.005}, 0.01, n, ov));
}

TEST(Wall, CylinderHoldsParticlesInside) {
  Wall w;
  w.shape = WallShape::Cylinder;
  w.point = {};
  w.normal = {0, 0, 1};
  w.radius = 0.1;
  w.half_length = 0.2;
  Vec3 n;
  double ov;
  ASSERT_TRUE(wall_contact(w, {0.095, 0, 0}, 0.01, n, ov));
  EXPECT_NEAR(ov, 0.005, 1e-12);
  EXPECT_NEAR(n.x, -1.0, 1e-12);                               // inward
  EXPECT_FALSE(wall_contact(w, {0.095, 0, 0.3}, 0.01, n, ov)); // beyond the end
  EXPECT_NEAR(w.stress_area(), 2 * M_PI * 0.1 * 0.4, 1e-12);
}

TEST(Wall, ServoDrivesAPlatenToItsTargetStress) {
  // A fixed sphere under a servo-controlled rectangle: the platen must settle where
  // k_n^w overlap / A = target.
  Scene s;
  Material m;
  m.name = "rock";
  s.materials.push_back(m);
  s.options.gravity = {};
  s.particles.add({0, 0, 0}, 0.01, 2650, 0, 3, {}, {}, kFixedTranslation | kFixedRotation);
  Wall w;
  w.name = "platen";
  w.shape = WallShape::Rectangle;
  w.point = {0, 0, 0.0105};
  w.normal = {0, 0, -1};
  w.half_u = w.half_v = 0.01;
  w.contact.kn = 1e6;
  w.contact.ks = 5e5;
  w.servo.enabled = true;
  w.servo.target_stress = 1e5; // Pa on 4e-4 m^2: 40 N
  w.servo.max_velocity = 0.05;
  s.walls.push_back(w);
  s.options.time_step = 1e-6;
  Simulation sim(std::move(s));
  sim.run_steps(20000);
  EXPECT_NEAR(sim.walls()[0].stress(), 1e5, 1e5 * 1e-3);
  EXPECT_NEAR(sim.walls()[0].normal_force, 40.0, 0.04);
}
