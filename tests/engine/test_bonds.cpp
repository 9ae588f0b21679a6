// Bond infrastructure with the contact bond model: tensile and shear failure at the stated
// strengths, cracks recorded consistently, bonded pairs owned by the bond (not the contact law).
#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>

using namespace rl;

namespace {
Scene two_spheres(Vec3 v_right) {
  Scene s;
  Material m;
  m.name = "rock";
  m.kn = 1e6;
  m.ks = 5e5;
  s.materials.push_back(m);
  s.options.gravity = {};
  s.options.time_step = 2e-6;
  s.particles.add({0, 0, 0}, 0.01, 2650, 0, 3, {}, {}, kFixedTranslation | kFixedRotation);
  s.particles.add({0.02, 0, 0}, 0.01, 2650, 0, 3, v_right, {}, kFixedTranslation | kFixedRotation);
  BondParams g;
  g.name = "matrix";
  g.kn = 1e6;
  g.ks = 5e5;
  g.phi_nt = 10; // N
  g.phi_s = 20;  // N
  g.tan_phi_r = 0.5;
  s.bond_groups.push_back(g);
  return s;
}
} // namespace

TEST(ContactBond, BreaksInTensionAtItsStrength) {
  Simulation sim(two_spheres({1e-3, 0, 0})); // pulled apart at 1 mm/s (prescribed)
  ASSERT_EQ(sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("contact_bond")), 0), 1u);
  double max_tension = 0;
  for (int k = 0; k < 20000 && sim.bonds().intact[0]; ++k) {
    sim.step();
    max_tension = std::max(max_tension, -sim.bonds().state[0].fn);
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BreakMode::Tensile);
  // it fails on the first step above phi_nt: within one step's force increment (kn v dt)
  EXPECT_NEAR(max_tension, 10.0, 1e6 * 1e-3 * 2e-6 + 1e-9);
  EXPECT_EQ(sim.bonds().intact_count(), 0u);
  EXPECT_NEAR(sim.cracks()[0].normal.x, 1.0, 1e-12);
}

TEST(ContactBond, BreaksInShearAtItsStrength) {
  Simulation sim(two_spheres({0, 2e-3, 0})); // sheared sideways
  sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("contact_bond")), 0);
  double max_shear = 0;
  for (int k = 0; k < 20000 && sim.bonds().intact[0]; ++k) {
    sim.step();
    max_shear = std::max(max_shear, norm(sim.bonds().state[0].fs));
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BreakMode::Shear);
  EXPECT_NEAR(max_shear, 20.0, 5e5 * 2e-3 * 2e-6 + 1e-9);
  EXPECT_GT(sim.ledger().dissipated_bond, 0.0); // its strain energy was released
}

TEST(ContactBond, BondedPairIsNotAlsoAContact) {
  Scene s = two_spheres({});
  s.particles.pos[1].x = 0.0199; // overlapping by 0.1 mm
  Simulation sim(std::move(s));
  sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("contact_bond")), 0);
  sim.step();
  // Only the bond acts: compression kn * overlap = 100 N, not twice that.
  EXPECT_NEAR(sim.particles().force[1].x, 100.0, 1e-6);
  EXPECT_EQ(sim.touching_contacts(), 0u);
}
