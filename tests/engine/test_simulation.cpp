// The stage loop: time-step checks, instability diagnosis, 2D discs and thread-count identity.
#include "bond/bond_registry.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

using namespace rl;

namespace {
Scene pair_scene(double v) {
  Scene s;
  Material m;
  m.name = "rock";
  m.kn = 1e5;
  m.ks = 5e4;
  s.materials.push_back(m);
  s.options.gravity = {};
  s.particles.add({0, 0, 0}, 0.01, 2650, 0, 3, {v, 0, 0});
  s.particles.add({0.0201, 0, 0}, 0.01, 2650, 0, 3, {-v, 0, 0});
  return s;
}

Scene dense_scene(std::size_t n) {
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e5;
  m.ks = 5e4;
  m.friction = 0.4;
  m.damping_normal = 0.1;
  s.materials.push_back(m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  const long side = long(std::cbrt(double(n))) + 1;
  for (long z = 0; z < side; ++z)
    for (long y = 0; y < side; ++y)
      for (long x = 0; x < side && s.particles.size() < n; ++x)
        s.particles.add({x * 0.0199, y * 0.0199, z * 0.0199}, 0.01 * (0.98 + 0.02 * U(rng)), 2650,
                        0, 3, {0.01 * (U(rng) - 0.5), 0.01 * (U(rng) - 0.5), 0});
  Wall floor;
  floor.name = "floor";
  floor.point = {0, 0, -0.0101};
  floor.normal = {0, 0, 1};
  floor.contact.kn = 2e5;
  floor.contact.ks = 1e5;
  floor.contact.mu = 0.3;
  floor.contact.beta_n = 0.1;
  s.walls.push_back(floor);
  s.options.local_damping = 0.1;
  return s;
}
} // namespace

TEST(Simulation, RefusesATimeStepAboveCriticalAndSaysWhatItIs) {
  Scene s = pair_scene(0.1);
  s.options.time_step = 1e-2;
  try {
    Simulation sim(std::move(s));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("above the critical step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.000298"), std::string::npos) << msg; // sqrt(I / (k_s r^2)) for this pair
  }
}

TEST(Simulation, DefaultStepIsSafetyFactorTimesCritical) {
  Simulation sim(pair_scene(0.1));
  EXPECT_NEAR(sim.dt(), 0.3 * sim.critical_dt(), 1e-18);
  const double m = 4.0 / 3.0 * M_PI * 1e-6 * 2650;
  EXPECT_NEAR(sim.critical_dt(), std::min(std::sqrt(m / 1e5), std::sqrt(0.4 * m / 5e4)), 1e-12);
}

// A parallel-bonded pair presents its grains' and its cement's springs together to the critical
// step (bond_registry.hpp, ParallelBond::stiffness): k_n + k_n_bar A in translation, and in
// rotation (k_s + k_s_bar A) r^2 plus the stiffer of the cement's bending k_n_bar I and twisting
// k_s_bar J (Table 3's bond between two 5 mm grains: the cement adds 4 % to the normal spring).
TEST(Simulation, ParallelBondCriticalStepCountsGrainsAndCement) {
  Scene s;
  Material m;
  m.kn = 6e8, m.ks = 2.4e8;
  s.materials.push_back(m);
  s.options.gravity = {};
  const double r = 5e-3, rho = 2390;
  s.particles.add({0, 0, 0}, r, rho, 0, 3);
  s.particles.add({2 * r, 0, 0}, r, rho, 0, 3);
  BondParams b;
  b.name = "cement";
  b.kn = 6e8, b.ks = 2.4e8, b.kn_bar = 3e11, b.ks_bar = 1.2e11, b.radius_multiplier = 1;
  b.sigma_bar = b.tau_bar = 1e12;
  s.bond_groups.push_back(b);
  BondList& B = s.bonds; // in the scene before construction, as the rockfall lab builds a block
  B.i = {0}, B.j = {1}, B.model = {std::uint8_t(bond_model_index("parallel_bond"))}, B.group = {0};
  B.family = {BondFamily::Matrix}, B.intact = {1}, B.state = {BondState{}};
  B.force = B.torque_i = B.torque_j = {Vec3{}};
  Simulation sim(std::move(s));
  const double mass = 4.0 / 3.0 * M_PI * r * r * r * rho, inertia = 0.4 * mass * r * r;
  const double A = M_PI * r * r, I = 0.25 * M_PI * r * r * r * r, J = 2 * I;
  const double kt = b.kn + b.kn_bar * A;
  const double kr = (b.ks + b.ks_bar * A) * r * r + std::max(b.kn_bar * I, b.ks_bar * J);
  EXPECT_NEAR(sim.critical_dt() / std::min(std::sqrt(mass / kt), std::sqrt(inertia / kr)), 1.0,
              1e-12);
  EXPECT_LT(sim.critical_dt(), 0.98 * std::sqrt(mass / b.kn)); // not the grains' spring alone
}

TEST(Simulation, NonFiniteStateStopsWithParticleAndStep) {
  Simulation sim(pair_scene(0.1));
  sim.run_steps(3);
  sim.particles().vel[1].x = std::nan("");
  try {
    sim.run_steps(2);
    FAIL() << "expected an InstabilityError";
  } catch (const InstabilityError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("particle 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step 3"), std::string::npos) << msg;
  }
}

TEST(Simulation, ExplodingOverlapIsDiagnosed) {
  Scene s = pair_scene(200.0); // 200 m/s into a soft spring
  s.options.time_step = 1e-5;
  Simulation sim(std::move(s));
  try {
    sim.run_steps(2000);
    FAIL() << "expected an InstabilityError";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("exploding overlap"), std::string::npos) << e.what();
  }
}

TEST(Simulation, DiscsStayInTheirPlaneWithDiscInertia) {
  Scene s = pair_scene(0.5);
  s.options.dim = 2;
  s.particles = Particles{};
  s.particles.add({0, 0, 0}, 0.01, 2650, 0, 2, {0.5, 0.2, 0.3}, {1, 1, 1});
  s.particles.add({0.0205, 0.003, 0}, 0.01, 2650, 0, 2, {-0.5, 0, 0});
  Simulation sim(std::move(s));
  EXPECT_NEAR(sim.particles().mass[0], M_PI * 1e-4 * 2650, 1e-12);
  EXPECT_NEAR(sim.particles().inertia[0], 0.5 * sim.particles().mass[0] * 1e-4, 1e-15);
  sim.run_steps(2000);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(sim.particles().pos[i].z, 0.0);
    EXPECT_EQ(sim.particles().omega[i].x, 0.0);
    EXPECT_EQ(sim.particles().omega[i].y, 0.0);
  }
}

TEST(Simulation, ResultsAreBitIdenticalForOneAndTwoThreads) {
  auto run = [](int threads) {
    Scene s = dense_scene(6000); // large enough that every stage runs in parallel
    s.options.threads = threads;
    Simulation sim(std::move(s));
    sim.run_steps(300);
    return sim;
  };
  const int before = omp_get_max_threads();
  Simulation a = run(1);
  Simulation b = run(2);
  omp_set_num_threads(before);
  ASSERT_GT(a.touching_contacts(), 1000u);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  EXPECT_EQ(0, std::memcmp(pa.pos.data(), pb.pos.data(), pa.pos.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.vel.data(), pb.vel.data(), pa.vel.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.omega.data(), pb.omega.data(), pa.omega.size() * sizeof(Vec3)));
  EXPECT_EQ(a.ledger().total(), b.ledger().total());
}
