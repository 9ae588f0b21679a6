// Deactivation (engine/core/deactivation.cpp): resting islands sleep and cost nothing, still load
// what they rest on and keep their strain energy in the ledger; an awake body or a moving wall
// wakes them; bodies that leave the domain are taken out and reported. Identical for any thread
// count, and a threshold nothing reaches changes no bit of the result.
#include "body/clump_builder.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

using namespace rl;

namespace {

constexpr double kR = 0.01, kRho = 2650;

Material grain() {
  Material m;
  m.name = "grain";
  m.density = kRho;
  m.kn = 1e5;
  m.ks = 5e4;
  m.friction = 0.4;
  m.damping_normal = 0.3;
  m.damping_shear = 0.3;
  return m;
}

Wall floor_wall() {
  Wall w;
  w.name = "floor";
  w.point = {0, 0, 0};
  w.normal = {0, 0, 1};
  w.contact.kn = 2e5;
  w.contact.ks = 1e5;
  w.contact.mu = 0.4;
  w.contact.beta_n = 0.3;
  w.contact.beta_s = 0.3;
  return w;
}

// The settings of every scene here: a body slower than 2 mm/s for 50 ms sleeps.
void sleepy(SceneOptions& o, double sleep_speed = 2e-3) {
  o.safety_factor = 0.3;
  o.sleep_speed = sleep_speed;
  o.sleep_time = 0.05;
}

// A side x side x layers simple-cubic stack of spheres resting on the floor in a box (slightly
// jittered radii), optionally with a ball released `drop` above its top: a heap that settles.
Scene heap(int side, int layers, double drop = 0, double sleep_speed = 2e-3) {
  Scene s;
  s.materials.push_back(grain());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        s.particles.add({x * 2 * kR, y * 2 * kR, kR + z * 2 * kR}, kR * (1 + 0.002 * U(rng)), kRho,
                        0, 3);
  if (drop > 0)
    s.particles.add({(side - 1) * kR, (side - 1) * kR, layers * 2 * kR + kR + drop}, kR, kRho, 0,
                    3);
  s.walls.push_back(floor_wall());
  // Four side walls touching the outer spheres: a cubic stack is only stable confined.
  for (int ax = 0; ax < 2; ++ax)
    for (int hi = 0; hi < 2; ++hi) {
      Wall w = floor_wall();
      w.name = std::string("side_") + "xy"[ax] + (hi ? "max" : "min");
      w.point = {};
      w.point[ax] = hi ? (2 * side - 1) * kR : -kR;
      w.normal = {};
      w.normal[ax] = hi ? -1 : 1;
      s.walls.push_back(w);
    }
  sleepy(s.options, sleep_speed);
  return s;
}

double weight(const Simulation& sim) {
  double m = 0;
  for (double mi : sim.particles().mass)
    m += mi;
  return m * 9.81;
}

void run_for(Simulation& sim, double t) {
  while (sim.time() < t)
    sim.step();
}

} // namespace

TEST(Deactivation, AThresholdNothingReachesChangesNoBit) {
  // The machinery (strain caches, checks, island search) runs but nothing sleeps: the state is
  // bit-identical to a run without deactivation.
  Scene a = heap(4, 3, 0.05, 0), b = heap(4, 3, 0.05, 1e-30);
  Simulation sa(std::move(a)), sb(std::move(b));
  run_for(sa, 0.3);
  run_for(sb, 0.3);
  ASSERT_EQ(sb.sleep_events(), 0u);
  const auto& P = sa.particles();
  const auto& Q = sb.particles();
  EXPECT_EQ(std::memcmp(P.pos.data(), Q.pos.data(), P.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(P.vel.data(), Q.vel.data(), P.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(sa.ledger().total(), sb.ledger().total());
}

TEST(Deactivation, ASettledHeapSleepsCostsNothingAndStillLoadsTheFloor) {
  Simulation sim(heap(5, 3));
  const std::size_t n = sim.particles().size();
  const double e0 = sim.ledger().total();
  run_for(sim, 1.0);
  ASSERT_EQ(sim.asleep_particles(), n) << "the heap is at rest after 1 s";
  EXPECT_EQ(sim.visited_pairs(), 0u); // no contact pair is evaluated any more
  // The sleeping heap still rests on its walls with its whole weight (the floor and, by friction,
  // the sides: their contacts' last forces), and keeps doing so.
  auto carried = [&] {
    double fz = 0;
    for (const Wall& w : sim.walls())
      fz -= w.force.z;
    return fz;
  };
  const int floor_contacts = sim.walls()[0].contacts;
  EXPECT_NEAR(carried(), weight(sim), 1e-3 * weight(sim));
  // Nothing moves while it sleeps; its strain energy stays in the ledger, which still closes.
  const std::vector<Vec3> x = sim.particles().pos;
  const Ledger L1 = sim.ledger();
  sim.run_steps(2000);
  EXPECT_EQ(std::memcmp(x.data(), sim.particles().pos.data(), n * sizeof(Vec3)), 0);
  EXPECT_NEAR(carried(), weight(sim), 1e-3 * weight(sim));
  EXPECT_EQ(sim.walls()[0].contacts, floor_contacts);
  const Ledger L2 = sim.ledger();
  EXPECT_GT(L2.strain, 0);
  EXPECT_EQ(L2.strain, L1.strain);
  EXPECT_EQ(L2.total(), L1.total());
  // The ledger drifts no more than without sleeping (its error is the contacts' onset and release
  // between steps, the same in both runs).
  const double scale = weight(sim) * 3 * 2 * kR; // potential energy of the heap, J
  Simulation ref(heap(5, 3, 0, 0));
  run_for(ref, sim.time());
  const double drift = std::abs(L2.total() - e0), drift_ref = std::abs(ref.ledger().total() - e0);
  std::printf("ledger drift: %.3g J sleeping, %.3g J without (heap potential %.3g J)\n", drift,
              drift_ref, scale);
  EXPECT_LT(drift, drift_ref + 1e-4 * scale);
  // What sleeping removed is the residual kinetic energy: tiny.
  EXPECT_GT(L2.deactivated, 0);
  EXPECT_LT(L2.deactivated, 1e-4 * scale);
}

TEST(Deactivation, ABallDroppedOnTheSleepingHeapWakesIt) {
  // The ball is released 0.6 m above the heap: it lands at t = 0.35 s, after the heap slept.
  Simulation sim(heap(5, 3, 0.6));
  const std::size_t n = sim.particles().size(), ball = n - 1;
  run_for(sim, 0.3);
  ASSERT_EQ(sim.asleep_particles(), n - 1) << "the heap sleeps, the falling ball does not";
  EXPECT_FALSE(sim.asleep(ball));
  const std::vector<Vec3> x = sim.particles().pos;
  const std::uint64_t woken = sim.wake_events();
  run_for(sim, 0.45);
  EXPECT_GT(sim.wake_events(), woken);
  // The top-layer sphere under the ball moved.
  const std::size_t under = 2 * 25 + 2 * 5 + 2; // centre of the top layer
  EXPECT_GT(norm(sim.particles().pos[under] - x[under]), 1e-6);
  // The ledger closes through the wake and the impact as well as without sleeping.
  Simulation ref(heap(5, 3, 0.6, 0));
  run_for(ref, 0.45);
  const double W0 = sim.particles().mass[ball] * 9.81 * 0.6;
  const double e0 = Simulation(heap(5, 3, 0.6)).ledger().total();
  const double drift = std::abs(sim.ledger().total() - e0),
               drift_ref = std::abs(ref.ledger().total() - e0);
  std::printf("ledger drift: %.3g J sleeping, %.3g J without (ball's W0 %.3g J)\n", drift,
              drift_ref, W0);
  EXPECT_LT(drift, drift_ref + 1e-3 * W0);
  // ... and the ball and the sphere it hit end where they end without sleeping (the only
  // difference is the residual motion sleeping removed: ~1e-3 m/s).
  EXPECT_LT(norm(sim.particles().pos[ball] - ref.particles().pos[ball]), 0.01 * kR);
  EXPECT_LT(norm(sim.particles().pos[under] - ref.particles().pos[under]), 0.01 * kR);
}

TEST(Deactivation, AWallThatStartsMovingWakesWhatRestsOnIt) {
  // (A smaller stack keeps one sphere spinning about its vertical contact normal, which no
  // contact resists: it is not at rest and rightly keeps its island awake.)
  Simulation sim(heap(5, 3));
  run_for(sim, 1.0);
  ASSERT_EQ(sim.asleep_particles(), sim.particles().size());
  sim.walls()[0].velocity = {0, 0, 0.05}; // the floor rises
  sim.step();
  EXPECT_EQ(sim.asleep_particles(), 0u);
  const double z0 = sim.particles().pos[0].z;
  run_for(sim, sim.time() + 0.05);
  EXPECT_GT(sim.particles().pos[0].z, z0 + 1e-3); // carried up by the floor
}

TEST(Deactivation, IdenticalForOneAndTwoThreads) {
  auto final_state = [](int threads) {
    Scene s = heap(8, 4, 0.3); // > 1,024 pairs: the pair loop runs in several blocks
    s.options.threads = threads;
    Simulation sim(std::move(s));
    run_for(sim, 0.5);
    return std::make_pair(sim.particles().pos, sim.ledger().total());
  };
  const auto a = final_state(1), b = final_state(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(a.first.size(), b.first.size());
  EXPECT_EQ(std::memcmp(a.first.data(), b.first.data(), a.first.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(a.second, b.second);
}

TEST(Deactivation, ABodyLeavingTheDomainIsTakenOutWhereItLeft) {
  Scene s;
  s.materials.push_back(grain());
  const double v = 2.0; // m/s, along x, no gravity: it crosses x = 0.5 m at t = 0.25 s
  s.particles.add({0, 0, 0}, kR, kRho, 0, 3, {v, 0, 0});
  s.options.gravity = {};
  s.options.domain_min = {-0.5, -0.5, -0.5};
  s.options.domain_max = {0.5, 0.5, 0.5};
  s.options.time_step = 1e-4;
  Simulation sim(std::move(s));
  const double e0 = sim.ledger().total();
  run_for(sim, 0.4);
  ASSERT_EQ(sim.exits().size(), 1u);
  const DomainExit& e = sim.exits()[0];
  // Checked every 10 steps: it is seen out within 10 steps of crossing.
  EXPECT_GE(e.time, 0.25 - 1e-12);
  EXPECT_LE(e.time, 0.25 + 10 * 1e-4 + 1e-12);
  EXPECT_NEAR(e.velocity.x, v, 1e-12);
  EXPECT_EQ(sim.exited_particles(), 1u);
  EXPECT_NEAR(sim.particles().pos[0].x, e.position.x, 1e-15); // frozen where it left
  EXPECT_EQ(norm(sim.velocity(0)), 0.0);
  const Ledger L = sim.ledger();
  const double ke = 0.5 * sim.particles().mass[0] * v * v;
  EXPECT_NEAR(L.deactivated, ke, 1e-12 * ke);
  EXPECT_NEAR(L.total(), e0, 1e-12 * ke);
}

TEST(Deactivation, AClumpRestingOnAFloorSleepsAndWakesWhenHit) {
  Scene s;
  s.materials.push_back(grain());
  const double m = 2 * 4.0 / 3.0 * M_PI * kR * kR * kR * kRho;
  add_clump(s, {{{-kR, 0, 0}, kR}, {{kR, 0, 0}, kR}}, m,
            {0.4 * m * kR * kR, 2 * m * kR * kR, 2 * m * kR * kR}, {0, 0, 1.001 * kR}, Quat{}, 0);
  s.particles.add({0, 0, 0.5}, kR, kRho, 0, 3); // falls onto the clump at t = 0.31 s
  s.walls.push_back(floor_wall());
  sleepy(s.options);
  Simulation sim(std::move(s));
  run_for(sim, 0.25);
  EXPECT_TRUE(sim.asleep(0));
  EXPECT_TRUE(sim.asleep(1));
  EXPECT_EQ(norm(sim.clump_velocity(0)), 0.0);
  run_for(sim, 0.33);
  EXPECT_GT(sim.wake_events(), 0u);
  EXPECT_FALSE(sim.asleep(0));
}

TEST(Deactivation, ASphereRestingOnATriangleMeshSleepsAndStillLoadsIt) {
  Scene s;
  s.materials.push_back(grain());
  MeshWall m;
  m.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.contact = floor_wall().contact;
  s.meshes.push_back(m);
  s.particles.add({0.1, 0.2, 1.05 * kR}, kR, kRho, 0, 3);
  sleepy(s.options);
  Simulation sim(std::move(s));
  run_for(sim, 0.5);
  ASSERT_TRUE(sim.asleep(0));
  sim.run_steps(100);
  EXPECT_NEAR(sim.meshes()[0].normal_force, weight(sim), 1e-3 * weight(sim));
  EXPECT_EQ(sim.meshes()[0].contacts, 1);
}

TEST(Deactivation, RefusesBadSettings) {
  Scene a = heap(2, 1);
  a.options.sleep_speed = -1;
  EXPECT_THROW(Simulation{std::move(a)}, SceneError);
  Scene b = heap(2, 1);
  b.options.domain_min = {0, 0, 0};
  b.options.domain_max = {1, -1, 1};
  try {
    Simulation sim(std::move(b));
    FAIL() << "an inverted domain was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("domain_max"), std::string::npos) << e.what();
  }
}
