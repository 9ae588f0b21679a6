// Rigid clumps: free rotation conserves angular momentum and energy, a one-sphere clump bounces
// like a sphere, and an elongated clump dropped tilted starts to spin at the impact.
#include "body/clump_builder.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace rl;

namespace {
Scene base() {
  Scene s;
  Material m;
  m.name = "rock";
  m.kn = 1e5;
  m.ks = 5e4;
  m.friction = 0.5;
  s.materials.push_back(m);
  return s;
}
Wall floor_wall(double beta = 0) {
  Wall w;
  w.name = "floor";
  w.normal = {0, 0, 1};
  w.contact.kn = 1e5;
  w.contact.ks = 5e4;
  w.contact.mu = 0.5;
  w.contact.beta_n = beta;
  return w;
}
} // namespace

TEST(Clumps, FreeRotationConservesAngularMomentumAndEnergy) {
  Scene s = base();
  s.options.gravity = {};
  // Three distinct principal moments, spun about an axis near the intermediate one (the tennis
  // racket case: the hardest for an integrator).
  add_clump(s, {{{-0.02, 0, 0}, 0.01}, {{0.02, 0, 0}, 0.01}}, 0.05, {1e-6, 3e-6, 4e-6}, {}, Quat{},
            0, {}, {0.1, 5.0, 0.1});
  s.options.time_step = 1e-4;
  Simulation sim(std::move(s));
  sim.step();
  const Vec3 L0 = sim.clumps().ang_mom[0];
  const double e0 = sim.ledger().kinetic_rotation;
  double emax = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    emax = std::max(emax, std::abs(sim.ledger().kinetic_rotation - e0));
  }
  EXPECT_LT(norm(sim.clumps().ang_mom[0] - L0), 1e-12 * norm(L0));
  EXPECT_LT(emax, 1e-3 * e0);
  // the members moved rigidly: their distance is kept
  const auto& P = sim.particles();
  EXPECT_NEAR(norm(P.pos[1] - P.pos[0]), 0.04, 1e-12);
}

TEST(Clumps, OneSphereClumpBouncesLikeASphere) {
  const double r = 0.01, rho = 2650, m = 4.0 / 3.0 * M_PI * r * r * r * rho, I = 0.4 * m * r * r;
  const double beta = 0.1;
  auto rebound = [&](bool as_clump) {
    Scene s = base();
    s.walls.push_back(floor_wall(beta));
    if (as_clump)
      add_clump(s, {{{}, r}}, m, {I, I, I}, {0, 0, 0.0105}, Quat{}, 0, {0, 0, -1});
    else
      s.particles.add({0, 0, 0.0105}, r, rho, 0, 3, {0, 0, -1});
    s.options.time_step = 5e-6;
    s.options.gravity = {};
    Simulation sim(std::move(s));
    sim.run_steps(800);
    return as_clump ? sim.clump_velocity(0).z : sim.velocity(0).z;
  };
  const double vs = rebound(false), vc = rebound(true);
  const double e = std::exp(-M_PI * beta / std::sqrt(1 - beta * beta));
  EXPECT_NEAR(vs, e, 2e-3 * e);
  EXPECT_NEAR(vc, vs, 1e-9);
}

TEST(Clumps, TiltedRodStartsSpinningAtImpactAndLedgerCloses) {
  Scene s = base();
  s.walls.push_back(floor_wall(0));
  const double m = 0.03;
  // A rod of three spheres along its body x axis, tilted 30 degrees about y, falling.
  const Quat q = quat_from_rotation_vector({0, M_PI / 6, 0});
  add_clump(s, {{{-0.03, 0, 0}, 0.01}, {{0, 0, 0}, 0.01}, {{0.03, 0, 0}, 0.01}}, m,
            {1e-6, 1e-5, 1e-5}, {0, 0, 0.05}, q, 0, {0, 0, -1});
  s.options.time_step = 2e-6;
  Simulation sim(std::move(s));
  sim.step();
  const double total0 = sim.ledger().total();
  double wmax = 0, dev = 0;
  for (int k = 0; k < 40000; ++k) {
    sim.step();
    wmax = std::max(wmax, norm(sim.clump_angular_velocity(0)));
    dev = std::max(dev, std::abs(sim.ledger().total() - total0));
  }
  EXPECT_GT(wmax, 5.0); // rad/s: the off-centre impact spins it
  const double ke_in = 0.5 * m * 1.0;
  EXPECT_LT(dev, 5e-3 * ke_in);
}

TEST(Clumps, MembersOfOneClumpDoNotTouchEachOther) {
  Scene s = base();
  s.options.gravity = {};
  // Two members overlapping by half a radius: a rigid body, not a contact.
  add_clump(s, {{{-0.0075, 0, 0}, 0.01}, {{0.0075, 0, 0}, 0.01}}, 0.02, {1e-6, 2e-6, 2e-6}, {},
            Quat{}, 0);
  s.options.time_step = 1e-5;
  Simulation sim(std::move(s));
  sim.run_steps(100);
  EXPECT_EQ(sim.touching_contacts(), 0u);
  EXPECT_EQ(norm(sim.clump_velocity(0)), 0.0);
  EXPECT_EQ(sim.ledger().strain, 0.0);
}

// Which mass a clump member's dashpot sees (SceneOptions::dashpot_member_mass). A flat square of
// four members lands on all four at once, in pure translation: total stiffness 4k on the body
// mass M. With the body's mass each dashpot is 2 beta sqrt(M k), so the whole impact is damped
// at 2 beta; with the members' own shares (M/4) it is damped at beta, like one sphere on one
// spring. Both restitutions are the analytic spring-dashpot exp(-pi z / sqrt(1 - z^2)).
TEST(Clumps, DashpotMassIsTheBodysOrTheMembersShare) {
  const double r = 0.01, rho = 2650, m = 4.0 / 3.0 * M_PI * r * r * r * rho, M = 4 * m;
  const double beta = 0.1;
  auto rebound = [&](bool member) {
    Scene s = base();
    s.walls.push_back(floor_wall(beta));
    const double a = 0.02, I = M * a * a;
    add_clump(s, {{{-a, -a, 0}, r}, {{a, -a, 0}, r}, {{-a, a, 0}, r}, {{a, a, 0}, r}}, M,
              {I, I, 2 * I}, {0, 0, 0.0105}, Quat{}, 0, {0, 0, -1});
    s.options.time_step = 1e-6; // ~1,000 steps per contact: the onset error of z = 0.2 < 0.1 %
    s.options.gravity = {};
    s.options.dashpot_member_mass = member;
    Simulation sim(std::move(s));
    sim.run_steps(4000);
    return sim.clump_velocity(0).z;
  };
  auto e = [](double z) { return std::exp(-M_PI * z / std::sqrt(1 - z * z)); };
  EXPECT_NEAR(rebound(false), e(2 * beta), 2e-3 * e(2 * beta));
  EXPECT_NEAR(rebound(true), e(beta), 2e-3 * e(beta));
}
