// Numerical-stability stress tests (fast; the long ones are in test_stability_extended.cpp).
// Each scene either runs stably (bounded energy, no NaN) or stops with a message that names the
// particle, step and cause. test_simulation.cpp already covers: a time_step above critical in
// the scene refused with its value, the default step, a NaN stop, an exploding-overlap stop and
// 1-vs-2-thread identity of a settling pack; this file does not repeat them.
#include "test_stability_scenes.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <functional>
#include <memory>

using namespace rl;
using namespace rl::stab;

namespace {

// The leapfrog's energy, measured with the synchronised velocity v(t) (Simulation::ledger), is
// not the conserved quantity: for one harmonic mode of frequency w it swings between H and
// H / (1 - c), c = (w dt / 2)^2, about the exactly conserved shadow energy H. So a bounded run's
// energy stays within c / (1 - c) of the oscillating energy, which is at most twice the largest
// kinetic energy seen (modes with random phases). Returns that bound for the stiffest mode w dt.
double leapfrog_bound(double w_dt) {
  const double c = 0.25 * w_dt * w_dt;
  return 2 * c / (1 - c);
}

// The highest frequency of the pack times the step, from the critical-step definition
// dt_c = min sqrt(m / sum k): for the normal springs Gershgorin gives w_max^2 <= 2 sum k / m, so
// w_max dt <= sqrt(2) sf; the translation-rotation shear mode of two free spheres has
// w = sqrt(7 k_s / m), i.e. w dt = 2 sf / 1.195 at most (rotational term of dt_c).
double w_dt_max(double sf) {
  return std::max(std::sqrt(2.0) * sf, 2 * sf / 1.195);
}

} // namespace

// ---- time step swept up to the critical one -------------------------------------------------

TEST(Stability, UndampedPackStaysBoundedForSafetyFactorsUpTo099) {
  for (double sf : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    Scene s = cubic_pack(5, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.02);
    s.options.safety_factor = sf;
    Simulation sim(std::move(s));
    const EnergyTrace t = run_energy(sim, 20000, 20);
    std::printf("sf %.2f: max dev %.3e  first %.3e second %.3e final %.3e  (bound %.3e)\n", sf,
                t.max_dev, t.max_dev_first_half, t.max_dev_second_half, t.final_dev,
                leapfrog_bound(w_dt_max(sf)));
    ASSERT_TRUE(t.finite) << "sf " << sf;
    EXPECT_TRUE(all_finite(sim));
    EXPECT_LT(t.max_dev, leapfrog_bound(w_dt_max(sf))) << "sf " << sf;
    // Bounded, not drifting: the second half of the run swings no wider than the first (measured
    // 0.88-0.99 of it; 1.25 leaves room for the beat of a few modes).
    EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half) << "sf " << sf;
  }
}

TEST(Stability, ChangingTheStepAboveCriticalIsRefusedNamingIt) {
  Scene s = cubic_pack(3, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0);
  Simulation sim(std::move(s));
  const double crit = sim.critical_dt();
  EXPECT_NO_THROW(sim.set_time_step(0.99 * crit));
  try {
    sim.set_time_step(1.01 * crit);
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    char want[32];
    std::snprintf(want, sizeof want, "%.4g", crit);
    EXPECT_NE(msg.find(want), std::string::npos) << msg;
  }
  EXPECT_EQ(sim.dt(), 0.99 * crit); // the refused request changed nothing
}

TEST(Stability, SafetyFactorAboveOneIsRefused) {
  Scene s = cubic_pack(3, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0);
  s.options.safety_factor = 1.2;
  try {
    Simulation sim(std::move(s));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("safety_factor"), std::string::npos) << e.what();
  }
}

// ---- a scene that becomes unstable mid-run ----------------------------------------------------

namespace {

// One sphere (r = 1 mm) resting on a floor under gravity, lightly damped, settled.
Scene sphere_on_floor() {
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e6;
  m.ks = 5e5;
  m.friction = 0.5;
  s.materials.push_back(m);
  s.options.local_damping = 0.5;
  s.particles.add({0, 0, 1e-3}, 1e-3, 2650, 0, 3);
  Wall floor;
  floor.name = "floor";
  floor.normal = {0, 0, 1};
  floor.contact.kn = 1e6;
  floor.contact.ks = 5e5;
  floor.contact.mu = 0.5;
  s.walls.push_back(floor);
  return s;
}

// Runs until an InstabilityError (returned) or `max_steps`; records the ledger's largest total.
std::string run_until_stopped(Simulation& sim, std::uint64_t max_steps, double* e_max = nullptr) {
  try {
    for (std::uint64_t k = 0; k < max_steps; ++k) {
      sim.step();
      if (e_max && k % 10 == 0) *e_max = std::max(*e_max, std::abs(sim.ledger().total()));
    }
  } catch (const InstabilityError& e) {
    return e.what();
  }
  return {};
}

} // namespace

TEST(Stability, WallMadeStifferThanTheStepAllowsStopsWithADiagnosis) {
  Simulation sim(sphere_on_floor());
  sim.run_steps(20000); // settled
  const double e_before = std::abs(sim.ledger().total());
  sim.walls()[0].contact.kn *= 1e4; // w dt = 100 x 0.3: far beyond the leapfrog's limit of 2
  double e_max = 0;
  const std::string msg = run_until_stopped(sim, 200000, &e_max);
  std::printf("wall stiffened: %s (E before %.3e, max %.3e)\n", msg.c_str(), e_before, e_max);
  ASSERT_FALSE(msg.empty()) << "ran on with a step 30x above critical (energy " << e_max << " J)";
  EXPECT_EQ(sim.steps(), 20000u); // stopped at the first step with the stiffer wall
  EXPECT_NE(msg.find("particle 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("critical"), std::string::npos) << msg;
  EXPECT_NE(msg.find("floor"), std::string::npos) << msg; // the cause: the wall's stiffness
}

TEST(Stability, BondMadeStifferThanTheStepAllowsStopsWithADiagnosis) {
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e6;
  m.ks = 5e5;
  s.materials.push_back(m);
  s.options.gravity = {};
  s.particles.add({0, 0, 0}, 1e-3, 2650, 0, 3, {0, 0, 1e-3});
  s.particles.add({2e-3, 0, 0}, 1e-3, 2650, 0, 3, {0, 0, -1e-3});
  BondParams g;
  g.name = "matrix";
  g.kn = 1e6;
  g.ks = 5e5;
  g.phi_nt = g.phi_s = 1e9; // never breaks
  s.bond_groups.push_back(g);
  Simulation sim(std::move(s));
  sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("contact_bond")), 0);
  sim.run_steps(2000);
  sim.scene().bond_groups[0].kn *= 1e4;
  const std::string msg = run_until_stopped(sim, 200000);
  std::printf("bond stiffened: %s\n", msg.c_str());
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("critical"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bond"), std::string::npos) << msg;
}

TEST(Stability, ParticleShrunkInContactStopsWithADiagnosis) {
  Simulation sim(sphere_on_floor());
  sim.run_steps(20000);
  // Shrink the sphere tenfold in place (mass 1000x smaller, critical step 32x smaller), still
  // resting on the floor with the same overlap.
  auto& P = sim.particles();
  const double r = 1e-4, ov = P.radius[0] - P.pos[0].z;
  P.radius[0] = r;
  P.pos[0].z = r - ov;
  P.mass[0] = 4.0 / 3.0 * M_PI * r * r * r * 2650;
  P.inv_mass[0] = 1 / P.mass[0];
  P.inertia[0] = 0.4 * P.mass[0] * r * r;
  P.inv_inertia[0] = 1 / P.inertia[0];
  const std::string msg = run_until_stopped(sim, 200000);
  std::printf("shrunk: %s\n", msg.c_str());
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("particle 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("critical"), std::string::npos) << msg;
}

// ---- extreme inputs ---------------------------------------------------------------------------

TEST(Stability, StiffnessRatiosOf1e6RunBounded) {
  // k_s / k_n = 1e-6 and 1e6 (the rotational critical step takes over), and walls 1e6 stiffer
  // than the grains (the wall sets the step for every particle): undamped, bounded.
  struct Case {
    const char* name;
    double ks, k_wall;
  };
  for (const Case c : {Case{"ks/kn 1e-6", 1e1, 1e7}, Case{"ks/kn 1e6", 1e13, 1e7},
                       Case{"wall/grain 1e6", 5e6, 1e13}}) {
    // Stiff walls touch with the force of a grain contact (overlap 2e-9 r x 1e13 N/m = 20 N).
    Scene s = cubic_pack(4, 1e-3, 1e-3, 1e7, c.ks, 0.5, 0.02, c.k_wall > 1e7 ? 2e-9 : -1);
    for (auto& w : s.walls)
      w.contact.kn = c.k_wall;
    Simulation sim(std::move(s)); // default safety factor 0.3
    const EnergyTrace t = run_energy(sim, 20000, 20);
    std::printf("%s: dt %.3e max dev %.3e final %.3e\n", c.name, sim.dt(), t.max_dev, t.final_dev);
    ASSERT_TRUE(t.finite) << c.name;
    EXPECT_LT(t.max_dev, leapfrog_bound(w_dt_max(0.3))) << c.name;
  }
}

TEST(Stability, ServoConfinementAt200MPaIsReachedAndHeld) {
  // 125 grains (r = 1 mm, k_n = 1e8 N/m) under a servo platen at 200 MPa: 800 N per column,
  // 8e-6 m = 0.008 r per contact. The other five walls are fixed; local damping settles it.
  Scene s = cubic_pack(5, 1e-3, 1e-4, 1e8, 5e7, 0.5, 0);
  for (auto& w : s.walls) // frictionless side walls: the floor carries all of the platen's load
    w.contact.kn = 1e8, w.contact.ks = 5e7, w.contact.mu = w.normal.z != 0 ? 0.5 : 0.0;
  Wall& top = s.walls[5];
  ASSERT_EQ(top.name, "box_zmax");
  top.servo.enabled = true;
  top.servo.target_stress = 2e8;
  s.options.local_damping = 0.7;
  Simulation sim(std::move(s));
  std::string msg = run_until_stopped(sim, 30000);
  ASSERT_TRUE(msg.empty()) << msg;
  const double top_s = sim.walls()[5].stress(), bottom_s = sim.walls()[4].stress();
  std::printf("200 MPa: top %.4e bottom %.4e overlap %.4f r\n", top_s, bottom_s,
              max_overlap_ratio(sim));
  EXPECT_NEAR(top_s, 2e8, 2e8 * 1e-3);
  EXPECT_NEAR(bottom_s, 2e8, 2e8 * 1e-3); // no gravity: the floor carries the platen's load
}

TEST(Stability, ServoConfinementTooHighForTheStiffnessStopsWithAClearMessage) {
  // The same pack with k_n = 1e6: 200 MPa would need overlaps of 0.8 r per contact.
  Scene s = cubic_pack(5, 1e-3, 1e-4, 1e6, 5e5, 0.5, 0);
  for (auto& w : s.walls)
    w.contact.kn = 1e6, w.contact.ks = 5e5;
  s.walls[5].servo.enabled = true;
  s.walls[5].servo.target_stress = 2e8;
  s.options.local_damping = 0.7;
  Simulation sim(std::move(s));
  const std::string msg = run_until_stopped(sim, 200000);
  std::printf("soft 200 MPa: %s\n", msg.c_str());
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
}

TEST(Stability, TinyAndHugeParticlesInOneSceneSizeRatio100) {
  // A sphere of R = 50 mm on the floor and 300 grains of r = 0.5 mm raining onto it at 0.5 m/s.
  // The step is set by the grains; the cell grid by the big sphere. No grain may pass into it.
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e5;
  m.ks = 5e4;
  m.friction = 0.5;
  m.damping_normal = 0.2;
  s.materials.push_back(m);
  const double R = 0.05, r = 5e-4;
  s.particles.add({0, 0, R}, R, 2650, 0, 3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  while (s.particles.size() < 301) {
    // On the upper cap of the big sphere (45 degrees around the top), 0.5 to 2.5 r off its surface.
    const Vec3 u{U(rng), U(rng), 0.5 * (U(rng) + 1)};
    if (norm(u) > 1 || norm(u) < 0.1 || u.z < 0.7 * norm(u)) continue;
    const Vec3 x = Vec3{0, 0, R} + normalized(u) * (R + r * (2.5 + U(rng)));
    bool free = true;
    for (std::size_t k = 1; k < s.particles.size() && free; ++k)
      free = norm(s.particles.pos[k] - x) > 2.2 * r;
    if (free) s.particles.add(x, r, 2650, 0, 3, {0, 0, -0.5});
  }
  Wall floor;
  floor.name = "floor";
  floor.normal = {0, 0, 1};
  floor.contact.kn = 1e5;
  floor.contact.ks = 5e4;
  floor.contact.mu = 0.5;
  s.walls.push_back(floor);
  Simulation sim(std::move(s));
  double worst = 0;
  std::vector<std::uint8_t> landed(sim.particles().size(), 0);
  const double e0 = sim.ledger().total();
  double ke0 = 0;
  for (std::size_t i = 1; i < sim.particles().size(); ++i)
    ke0 += 0.5 * sim.particles().mass[i] * norm2(sim.particles().vel[i]);
  std::string msg;
  for (int k = 0; k < 8000 && msg.empty(); ++k) { // a grain's impact lasts ~12 steps
    msg = run_until_stopped(sim, 5);
    worst = std::max(worst, max_overlap_ratio(sim));
    for (std::size_t p = 0; p < sim.contacts().size(); ++p)
      if (sim.contacts().i[p] == 0 && sim.contacts().touching[p]) landed[sim.contacts().j[p]] = 1;
  }
  const std::size_t big_contacts = std::size_t(std::count(landed.begin(), landed.end(), 1));
  const double e1 = sim.ledger().total();
  std::printf("size ratio 100: dt %.3e worst overlap %.3e r, %zu grains landed on the big one, "
              "ledger change %.3e of the grains' KE, rebuilds %llu\n",
              sim.dt(), worst, big_contacts, (e1 - e0) / ke0, (unsigned long long)sim.rebuilds());
  ASSERT_TRUE(msg.empty()) << msg;
  EXPECT_TRUE(all_finite(sim));
  EXPECT_GT(big_contacts, 150u); // the grains land on the big sphere (the search finds them)
  // and do not sink in: the impact overlap is v sqrt(m/k) = 0.0037 r at 0.5 m/s (0.0029 measured)
  EXPECT_LT(worst, 0.01);
  // Ledger closure with ~12 steps per grain impact: within the 2.4% measured at 10 steps per
  // contact (docs/PERFORMANCE.md), here 0.9%.
  EXPECT_LT(std::abs(e1 - e0) / ke0, 0.03);
  EXPECT_LT(worst, 0.05); // and stay on its surface
}

TEST(Stability, InitialOverlapBeyondTheLimitIsRefusedAtStepZero) {
  Scene s;
  Material m;
  m.name = "grain";
  s.materials.push_back(m);
  s.options.gravity = {};
  s.particles.add({0, 0, 0}, 1e-3, 2650, 0, 3);
  s.particles.add({1.4e-3, 0, 0}, 1e-3, 2650, 0, 3); // overlap 0.6 r > max_overlap_ratio 0.5
  Simulation sim(std::move(s));
  const std::string msg = run_until_stopped(sim, 10);
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("step 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particles 0 and 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
}

TEST(Stability, InitialOverlapBelowTheLimitIsReleasedAsKineticEnergy) {
  // 64 grains, every lattice neighbour overlapping by 0.2 r, no walls, undamped: the pack flies
  // apart. The engine has no special overlap release: the stored strain energy becomes kinetic
  // energy, which the ledger must account for once the last contact has opened.
  Scene s = cubic_pack(4, 1e-3, 0.1, 1e7, 5e6, 0.5, 0);
  s.walls.clear();
  Simulation sim(std::move(s));
  sim.step();
  const Ledger L0 = sim.ledger();
  std::uint64_t k = 0;
  while (sim.touching_contacts() > 0 && k < 100000)
    sim.step(), ++k;
  const Ledger L1 = sim.ledger();
  const double closure = (L1.total() - L0.total()) / L0.strain;
  std::printf("overlap release: %llu steps, strain %.4e J -> kinetic %.4e J, closure %.3e\n",
              (unsigned long long)k, L0.strain, L1.kinetic(), closure);
  ASSERT_EQ(sim.touching_contacts(), 0u);
  EXPECT_TRUE(all_finite(sim));
  EXPECT_EQ(L1.strain, 0.0);
  EXPECT_LT(std::abs(closure), 0.02);
}

TEST(Stability, ZeroFrictionPackStaysBounded) {
  Scene s = cubic_pack(5, 1e-3, 1e-3, 1e7, 5e6, 0.0, 0.02);
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 20000, 20);
  std::printf("mu = 0: max dev %.3e first %.3e second %.3e\n", t.max_dev, t.max_dev_first_half,
              t.max_dev_second_half);
  ASSERT_TRUE(t.finite);
  EXPECT_LT(t.max_dev, leapfrog_bound(w_dt_max(0.3)));
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}

namespace {
Scene bonded_pack(int side, double bond_k_ratio, double strength, double v_amp) {
  Scene s = cubic_pack(side, 1e-3, 1e-3, 1e7, 5e6, 0.5, v_amp);
  BondParams g;
  g.name = "matrix";
  g.kn = 1e7 * bond_k_ratio;
  g.ks = 5e6 * bond_k_ratio;
  g.phi_nt = g.phi_s = strength; // N; a lattice contact carries 20 N
  g.tan_phi_r = 0.5;
  s.bond_groups.push_back(g);
  return s;
}
} // namespace

TEST(Stability, BondsFarStrongerOrWeakerThanContactsRunBounded) {
  struct Case {
    const char* name;
    double k_ratio, strength;
  };
  const auto cbm = std::uint8_t(bond_model_index("contact_bond"));
  for (const Case c : {Case{"strength 1e6 x", 1, 2e7}, Case{"strength 1e-6 x", 1, 2e-5},
                       Case{"stiffness 1e6 x", 1e6, 2e7}}) {
    Simulation sim(bonded_pack(5, c.k_ratio, c.strength, 0.02));
    const std::size_t made = sim.bond_contacts(1e-6, cbm, 0);
    const EnergyTrace t = run_energy(sim, 20000, 20);
    std::printf("%s: %zu bonds, %zu intact after, dt %.3e, max dev %.3e first %.3e second %.3e\n",
                c.name, made, sim.bonds().intact_count(), sim.dt(), t.max_dev, t.max_dev_first_half,
                t.max_dev_second_half);
    ASSERT_TRUE(t.finite) << c.name;
    EXPECT_EQ(made, 300u) << c.name; // 3 x 5 x 5 x 4 lattice neighbour pairs
    EXPECT_LT(t.max_dev, leapfrog_bound(w_dt_max(0.3))) << c.name;
    // Far stronger bonds never break; far weaker ones all do. (The 1e6 x stiffer ones lock in
    // 1e6 x the compression of the overlapping lattice, 2e7 N: half of them break when the pack
    // springs apart, and the energy stays bounded.)
    if (c.k_ratio == 1 && c.strength > 1) {
      EXPECT_EQ(sim.bonds().intact_count(), made) << c.name;
    }
    if (c.strength < 1) {
      EXPECT_EQ(sim.bonds().intact_count(), 0u) << c.name;
    }
  }
  // Bonds 1e6 x softer than the walls: the walls' prestress (10 N over 1e-6 m) throws the outer
  // grains inwards at ~1 m/s and 10 N/m bonds cannot stop them; the run stops naming the bond
  // (before the bonded-overlap check it ran on with grains 0.7 r inside each other).
  Simulation soft(bonded_pack(5, 1e-6, 2e7, 0.02));
  soft.bond_contacts(1e-6, cbm, 0);
  const std::string msg = run_until_stopped(soft, 20000);
  std::printf("stiffness 1e-6 x: %s\n", msg.c_str());
  EXPECT_NE(msg.find("bonded particles"), std::string::npos) << msg;
  EXPECT_NE(msg.find("too soft"), std::string::npos) << msg;
}

TEST(Stability, SoftBondedPairDrivenTogetherDoesNotPassThroughSilently) {
  // A bond 1e6 x softer than the contact it replaces owns the pair: nothing else stops the two
  // spheres from passing through each other at 1 m/s.
  Scene s = bonded_pack(1, 1e-6, 2e7, 0);
  s.walls.clear();
  s.particles = Particles{};
  s.particles.add({0, 0, 0}, 1e-3, 2650, 0, 3, {1, 0, 0});
  s.particles.add({2e-3, 0, 0}, 1e-3, 2650, 0, 3, {-1, 0, 0});
  Simulation sim(std::move(s));
  sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("contact_bond")), 0);
  const std::string msg = run_until_stopped(sim, 100000);
  const auto& P = sim.particles();
  std::printf("soft bond: %s; x0 %.4e x1 %.4e\n", msg.c_str(), P.pos[0].x, P.pos[1].x);
  ASSERT_FALSE(msg.empty()) << "the spheres passed through each other";
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bond"), std::string::npos) << msg;
}

// ---- determinism of the stress scenes ---------------------------------------------------------

TEST(Stability, StressScenesAreBitIdenticalForOneAndTwoThreadsAndRepeatedRuns) {
  // 2,197 grains (above the 2,048 at which loops go parallel), bonded, under a 200 MPa servo; and
  // the overlapping pack released. Each run three times: 1 thread, 2 threads, 2 threads again.
  auto servo_bonded = [](int threads) {
    Scene s = bonded_pack(13, 10, 50, 0.01);
    for (auto& w : s.walls)
      w.contact.kn = 1e8;
    s.walls[5].servo.enabled = true;
    s.walls[5].servo.target_stress = 2e8;
    s.options.local_damping = 0.7;
    s.options.threads = threads;
    auto sim = std::make_unique<Simulation>(std::move(s));
    sim->bond_contacts(1e-6, std::uint8_t(bond_model_index("new_bond")), 0);
    sim->run_steps(100);
    return sim;
  };
  auto released = [](int threads) {
    Scene s = cubic_pack(13, 1e-3, 0.1, 1e7, 5e6, 0.5, 0.01);
    s.walls.clear();
    s.options.threads = threads;
    auto sim = std::make_unique<Simulation>(std::move(s));
    sim->run_steps(12); // mid-release: the contacts are still closed (all open after 21 steps)
    return sim;
  };
  const int before = omp_get_max_threads();
  for (const auto& make : {std::function<std::unique_ptr<Simulation>(int)>(servo_bonded),
                           std::function<std::unique_ptr<Simulation>(int)>(released)}) {
    const auto a = make(1), b = make(2), c = make(2);
    EXPECT_TRUE(bit_identical(*a, *b));
    EXPECT_TRUE(bit_identical(*b, *c));
    EXPECT_GT(a->touching_contacts(), 1000u);
  }
  omp_set_num_threads(before);
}

// ---- a stage the scene does not use costs nothing ---------------------------------------------

TEST(Stability, StagesTheSceneDoesNotUseAreNotRun) {
  // No walls, bonds or clumps: those stages are never entered (their timers stay exactly 0),
  // while the stages the scene has are timed. The engine has no sleeping of resting bodies: every
  // particle is integrated every step (see docs/PERFORMANCE.md).
  Scene s = cubic_pack(6, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.01);
  s.walls.clear();
  Simulation sim(std::move(s));
  sim.run_steps(200);
  const StageTimes& t = sim.stage_times();
  EXPECT_EQ(t.walls, 0.0);
  EXPECT_EQ(t.bonds, 0.0);
  EXPECT_EQ(t.clumps, 0.0);
  EXPECT_GT(t.contacts, 0.0);
  EXPECT_GT(t.integrate, 0.0);
}

TEST(Stability, UndampedElasticPackOver1e5StepsDoesNotDrift) {
  // The extended suite runs 1e6 steps; this is the fast tenth of it on a smaller pack.
  Scene s = cubic_pack(5, 1e-3, 1e-3, 1e7, 5e6, 0.5, 0.02);
  Simulation sim(std::move(s));
  const EnergyTrace t = run_energy(sim, 100000, 50);
  std::printf("1e5 steps: max dev %.3e first %.3e second %.3e final %.3e\n", t.max_dev,
              t.max_dev_first_half, t.max_dev_second_half, t.final_dev);
  ASSERT_TRUE(t.finite);
  EXPECT_LT(t.max_dev, 0.01); // 1% of the largest kinetic energy (see the extended test)
  EXPECT_LT(t.max_dev_second_half, 1.25 * t.max_dev_first_half);
}
