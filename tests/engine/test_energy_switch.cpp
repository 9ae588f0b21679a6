// SceneOptions::energy: the energy ledger is a real switch. Off, the strain, dissipation and wall
// work terms are not computed, the motion is the same bit for bit, and ledger() refuses.
#include "test_stability_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace {

using namespace rl;

// A frictional, damped pack that moves: contacts open and close and slip, walls push, gravity.
Scene moving_pack() {
  Scene s = stab::cubic_pack(6, 1e-3, 1e-3, 1e7, 5e6, 0.3, 0.2);
  s.materials[0].damping_normal = 0.1;
  s.materials[0].damping_shear = 0.05;
  for (auto& w : s.walls)
    w.contact.beta_n = 0.1;
  s.walls[5].velocity = {0, 0, -0.05}; // the top wall presses: wall work
  s.options.gravity = {0, 0, -9.81};
  s.options.local_damping = 0.1;
  return s;
}

// The same pack with every touching lattice pair bonded (new bond model or smooth joints on an
// inclined plane, damped, weak enough that some bonds break).
enum class Bonds { none, new_bond, smooth_joint };

void bond_it(Simulation& sim, Bonds model) {
  BondParams g;
  g.name = "matrix";
  g.kn = 1e7;
  g.ks = 5e6;
  g.beta_n = 0.05;
  g.beta_s = 0.05;
  g.phi_nt = 0.01; // weak against the pack's ~20 N contact forces: bonds break in shear
  g.phi_s = 0.01;
  g.tan_phi1 = 0.01;
  g.tan_phi2 = 0.01;
  g.phi_ncr = 10;
  g.tan_phi_r = 0.3;
  g.joint_normal = Vec3{0, 0.5, std::sqrt(0.75)}; // a bedding plane at 30 deg (smooth joints)
  sim.scene().bond_groups.push_back(g);
  const char* name = model == Bonds::smooth_joint ? "smooth_joint" : "new_bond";
  sim.bond_contacts(1e-6, std::uint8_t(bond_model_index(name)), 0);
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same_motion(Bonds bonds) {
  const bool bonded = bonds != Bonds::none;
  Scene on = moving_pack(), off = moving_pack();
  off.options.energy = false;
  Simulation a(std::move(on)), b(std::move(off));
  if (bonded) bond_it(a, bonds), bond_it(b, bonds);
  a.run_steps(600);
  b.run_steps(600);
  EXPECT_TRUE(same_bits(a.particles().pos, b.particles().pos));
  EXPECT_TRUE(same_bits(a.particles().vel, b.particles().vel));
  EXPECT_TRUE(same_bits(a.particles().omega, b.particles().omega));
  for (std::size_t w = 0; w < a.walls().size(); ++w)
    EXPECT_EQ(a.walls()[w].normal_force, b.walls()[w].normal_force);
  EXPECT_EQ(a.cracks().size(), b.cracks().size());
  // The run moved, slipped and (bonded) broke: the switch was tested on real work.
  const Ledger L = a.ledger();
  EXPECT_GT(L.dissipated_viscous, 0);
  EXPECT_GT(L.dissipated_local, 0);
  EXPECT_NE(L.wall_work, 0);
  if (bonded) {
    EXPECT_GT(a.cracks().size(), 0u);
  }
  // Off: the ledger is refused, the kinetic energy is still there, equal to the ledger's.
  EXPECT_THROW(b.ledger(), SceneError);
  EXPECT_FALSE(b.ledger_on());
  EXPECT_EQ(b.kinetic_energy(), L.kinetic());
  EXPECT_EQ(a.kinetic_energy(), L.kinetic());
}

TEST(EnergySwitch, OffGivesTheSameMotionBitForBit) {
  expect_same_motion(Bonds::none);
}

TEST(EnergySwitch, OffGivesTheSameMotionBitForBitWithBonds) {
  expect_same_motion(Bonds::new_bond);
}

TEST(EnergySwitch, OffGivesTheSameMotionBitForBitWithSmoothJoints) {
  expect_same_motion(Bonds::smooth_joint);
}

} // namespace
