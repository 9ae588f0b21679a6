// Long numerical-stability runs (label `extended`: ctest -L extended).
#include "test_stability_scenes.hpp"

#include <gtest/gtest.h>

using namespace rl;
using namespace rl::stab;

#include <cstdio>

// An undamped elastic pack (216 grains, every contact closed, random thermal velocities) over
// 10^6 steps at the default safety factor 0.3: the leapfrog is symplectic, so the ledger total
// may swing (shadow energy) but must not drift.
TEST(StabilityExtended, UndampedElasticPackOverAMillionStepsDoesNotDrift) {
  Scene s = cubic_pack(6, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.02);
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 1000000, 100);
  std::printf("1e6 steps: max dev %.3e first half %.3e second half %.3e final %.3e\n", t.max_dev,
              t.max_dev_first_half, t.max_dev_second_half, t.final_dev);
  ASSERT_TRUE(t.finite);
  EXPECT_TRUE(all_finite(sim));
  // Bound: 1% of the largest kinetic energy. The fast suite measures 0.53% over 2e4 steps at this
  // safety factor (the swing scales as sf^2, 0.06 sf^2); the analytic leapfrog bound is 13%.
  EXPECT_LT(t.max_dev, 0.01);
  // No drift: the second half of the run swings no wider than the first (+25% for mode beats).
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}

// The same at the edge of stability, safety factor 0.99, for 10^6 steps.
TEST(StabilityExtended, UndampedPackAtSafetyFactor099StaysBoundedOverAMillionSteps) {
  Scene s = cubic_pack(5, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.02);
  s.options.safety_factor = 0.99;
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 1000000, 100);
  std::printf("sf 0.99, 1e6 steps: max dev %.3e first half %.3e second half %.3e\n", t.max_dev,
              t.max_dev_first_half, t.max_dev_second_half);
  ASSERT_TRUE(t.finite);
  EXPECT_LT(t.max_dev, 0.1); // fast suite: 6.2% over 2e4 steps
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
