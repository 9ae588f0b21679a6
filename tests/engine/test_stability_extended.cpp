// Long numerical-stability runs (label `extended`: ctest -L extended).
#include "test_stability_scenes.hpp"

#include <gtest/gtest.h>

using namespace rl;
using namespace rl::stab;

#include <cstdio>

// Undamped elastic packs (every contact closed, random thermal velocities) over 10^6 steps.
// Measured (2026-12-12): with normal springs only (mu = 0: the shear force is capped at zero) the
// leapfrog is symplectic and the ledger swings without drift. With sticking incremental shear
// springs the ledger total used to creep upwards (+3.4 % of the largest kinetic energy after 10^6
// steps at safety factor 0.3): the stored shear force was turned by the whole step's spin about
// the normal before the increment, a first-order splitting whose error 1/2 (R F - F) . v_s dt per
// step does not average out (with the twist switched off the creep vanished; with frictionless
// walls too: the wall contacts, twisted by half the sphere's spin, carried it). The spring is now
// turned by half the spin before the increment and half after (contact.hpp,
// shear_spring_mid_step): second order, bounded like the frictionless pack. docs/PERFORMANCE.md.

// Normal springs only, default safety factor: bounded swing, no drift.
TEST(StabilityExtended, UndampedFrictionlessPackOverAMillionStepsDoesNotDrift) {
  Scene s = cubic_pack(6, 1e-3, 1e-3, 1e7, 5e6, 0.0, 0.02);
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 1000000, 100);
  std::printf("mu 0, 1e6 steps: max dev %.3e first half %.3e second half %.3e final %.3e\n",
              t.max_dev, t.max_dev_first_half, t.max_dev_second_half, t.final_dev);
  ASSERT_TRUE(t.finite);
  EXPECT_TRUE(all_finite(sim));
  // 1% of the largest kinetic energy: the fast suite's 2e4-step swing at this safety factor is
  // 0.45%; the analytic leapfrog bound 13%.
  EXPECT_LT(t.max_dev, 0.01);
  // No drift: the second half swings no wider than the first (+25% for mode beats).
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}

// The same at the edge of stability, safety factor 0.99: still bounded, no drift.
TEST(StabilityExtended, UndampedFrictionlessPackAtSafetyFactor099OverAMillionSteps) {
  Scene s = cubic_pack(5, 1e-3, 1e-3, 1e7, 5e6, 0.0, 0.02);
  s.options.safety_factor = 0.99;
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 1000000, 100);
  std::printf("mu 0, sf 0.99, 1e6 steps: max dev %.3e first half %.3e second half %.3e\n",
              t.max_dev, t.max_dev_first_half, t.max_dev_second_half);
  ASSERT_TRUE(t.finite);
  EXPECT_LT(t.max_dev, 0.1); // fast suite, 3e5 steps: 5.1%
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}

// Sticking shear springs (mu = 0.5), default safety factor: bounded, no drift. Measured with the
// split twist: swing 0.63 % (first half 0.63 %, second 0.57 %, final +0.10 %); before it, 3.5 %
// and rising. Same bounds as the frictionless pack.
TEST(StabilityExtended, UndampedFrictionalPackOverAMillionStepsDoesNotDrift) {
  Scene s = cubic_pack(6, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.02);
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 1000000, 100);
  std::printf("mu 0.5, 1e6 steps: max dev %.3e first half %.3e second half %.3e final %.3e\n",
              t.max_dev, t.max_dev_first_half, t.max_dev_second_half, t.final_dev);
  ASSERT_TRUE(t.finite);
  EXPECT_LT(t.max_dev, 0.01);
  // No drift: the second half swings no wider than the first (+25% for mode beats).
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}

// A bounded box of 200 bouncing frictionless spheres under gravity, undamped, over 10^6 steps:
// contacts open and close (the ledger's error comes from onsets and releases between steps).
TEST(StabilityExtended, BouncingSpheresInABoxOverAMillionSteps) {
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e5;
  m.ks = 5e4;
  m.friction = 0;
  s.materials.push_back(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  const double r = 1e-3, L = 0.02;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        s.particles.add({(x + 0.5) * L / 5, (y + 0.5) * L / 5, (z + 0.5) * L / 5}, r, 2650, 0, 3,
                        {0.2 * U(rng), 0.2 * U(rng), 0.2 * U(rng)});
  for (int ax = 0; ax < 3; ++ax)
    for (int hi = 0; hi < 2; ++hi) {
      Wall w;
      w.name = std::string("box_") + "xyz"[ax] + (hi ? "max" : "min");
      w.point = {};
      w.point[ax] = hi ? (ax == 2 ? 2 * L : L) : 0;
      w.normal = {};
      w.normal[ax] = hi ? -1 : 1;
      w.contact.kn = 1e5;
      w.contact.ks = 5e4;
      w.contact.mu = 0;
      s.walls.push_back(w);
    }
  s.options.safety_factor = 0.1; // ~25 steps per contact
  Simulation sim(std::move(s));
  sim.step();
  const double e0 = sim.ledger().total();
  double ke_max = 0, worst = 0;
  for (int k = 0; k < 1000; ++k) {
    sim.run_steps(1000);
    const Ledger L = sim.ledger();
    ke_max = std::max(ke_max, L.kinetic());
    worst = std::max(worst, std::abs(L.total() - e0));
  }
  const double final_dev = (sim.ledger().total() - e0) / ke_max;
  std::printf("bouncing box: max dev %.3e, final %.3e of the largest kinetic energy\n",
              worst / ke_max, final_dev);
  EXPECT_TRUE(all_finite(sim));
  EXPECT_LT(worst / ke_max, 0.05);
}
