// The bond models of the lab, model by model: the new bond model fails exactly on its envelope
// (ch. I Eqs. 3-4, both branches of the bilinear shear strength), slides on the residual envelope
// after breakage (Eq. 5, or Eq. II.5), the parallel bond fails in bending at sigma = M R / I, and
// the calibration relations (Eqs. 6-7).
#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"
#include "lab/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace rl;

namespace {

BondParams table1_like() {
  BondParams p;
  p.name = "matrix";
  p.kn = 1.516e9;
  p.ks = 1.516e9;
  p.tan_phi1 = 0.27;
  p.tan_phi2 = 1.7;
  p.phi_nt = 0.32e5;
  p.phi_s = 0.9e5;
  p.phi_ncr = 2.1e5;
  p.tan_phi_r = 0.3;
  return p;
}

// Kinematics of a pair along x with a given overlap and a relative shear velocity along y.
BondKinematics pair_kinematics(double overlap, double v_shear, double v_normal, double dt) {
  BondKinematics k{};
  k.n = {1, 0, 0};
  k.gap = -overlap;
  k.v_rel = {v_normal, v_shear, 0};
  k.v_rel_now = k.v_rel;
  k.ri = k.rj = 0.008;
  k.m_eff = 1;
  k.dt = dt;
  return k;
}

struct Failure {
  BreakMode mode = BreakMode::None;
  double fn = 0, fs_max_intact = 0, fs_after = 0;
  int steps = 0;
};

// Shears an intact new bond at constant overlap until it breaks.
Failure shear_to_failure(const BondParams& p, double overlap, double v, double dt) {
  BondState s;
  Failure f;
  for (int n = 0; n < 1000000; ++n) {
    BondKinematics k = pair_kinematics(overlap, v, 0, dt);
    BondResult r;
    NewBond::compute(k, p, s, true, r);
    ++f.steps;
    if (r.broke != BreakMode::None) {
      f.mode = r.broke;
      f.fn = s.fn;
      f.fs_after = norm(s.fs);
      return f;
    }
    f.fs_max_intact = norm(s.fs);
    f.fn = s.fn;
  }
  return f;
}

} // namespace

TEST(NewBond, IsRegistered) {
  EXPECT_GE(bond_model_index("new_bond"), 0);
  EXPECT_GE(bond_model_index("parallel_bond"), 0);
  EXPECT_GE(bond_model_index("contact_bond"), 0);
}

TEST(NewBond, PeakEnvelopeIsEq4) {
  const BondParams p = table1_like();
  EXPECT_DOUBLE_EQ(new_bond_peak_shear(p, 0), 0.9e5);
  EXPECT_DOUBLE_EQ(new_bond_peak_shear(p, 1e5), 0.9e5 + 1e5 * 0.27);
  // above phi_ncr: phi_s + phi_ncr (tan1 - tan2) + F_n tan2, continuous at phi_ncr
  EXPECT_NEAR(new_bond_peak_shear(p, 2.1e5 * (1 + 1e-12)), 0.9e5 + 2.1e5 * 0.27, 1e-3);
  EXPECT_DOUBLE_EQ(new_bond_peak_shear(p, 3e5), 0.9e5 + 2.1e5 * (0.27 - 1.7) + 3e5 * 1.7);
  // tension side: phi_s + F_n tan1 down to the cut-off, nothing beyond
  EXPECT_DOUBLE_EQ(new_bond_peak_shear(p, -0.2e5), 0.9e5 - 0.2e5 * 0.27);
  EXPECT_DOUBLE_EQ(new_bond_peak_shear(p, -0.33e5), 0.0);
}

TEST(NewBond, ResidualEnvelopeIsEq5OrEqII5) {
  BondParams p = table1_like();
  EXPECT_DOUBLE_EQ(new_bond_residual_shear(p, -1), 0.0);
  EXPECT_DOUBLE_EQ(new_bond_residual_shear(p, 1e5), 1e5 * 0.27);
  EXPECT_DOUBLE_EQ(new_bond_residual_shear(p, 3e5), 2.1e5 * (0.27 - 1.7) + 3e5 * 1.7);
  p.residual_single_friction = true;
  EXPECT_DOUBLE_EQ(new_bond_residual_shear(p, 3e5), 3e5 * 0.3);
}

TEST(NewBond, FailsInTensionAtPhiNt) {
  const BondParams p = table1_like();
  BondState s;
  const double v = 1e-3, dt = 1e-6; // opening 1 mm/s
  double max_tension = 0;
  BreakMode mode = BreakMode::None;
  for (int n = 1; n < 100000 && mode == BreakMode::None; ++n) {
    BondKinematics k = pair_kinematics(0, 0, v, dt);
    k.gap = v * dt * n;
    BondResult r;
    NewBond::compute(k, p, s, true, r);
    if (r.broke != BreakMode::None)
      mode = r.broke;
    else
      max_tension = -s.fn;
  }
  EXPECT_EQ(mode, BreakMode::Tensile);
  EXPECT_LE(max_tension, p.phi_nt);
  EXPECT_GT(max_tension, p.phi_nt - p.kn * v * dt - 1e-9); // within one step's increment
}

TEST(NewBond, FailsInShearOnTheLowBranch) {
  const BondParams p = table1_like();
  const double overlap = 1e5 / p.kn; // F_n = 1e5 N < phi_ncr
  const double v = 1e-3, dt = 1e-6;
  const Failure f = shear_to_failure(p, overlap, v, dt);
  ASSERT_EQ(f.mode, BreakMode::Shear);
  const double env = p.phi_s + f.fn * p.tan_phi1;
  EXPECT_NEAR(f.fn, 1e5, 1e-6);
  EXPECT_LE(f.fs_max_intact, env);
  EXPECT_GT(f.fs_max_intact, env - p.ks * v * dt - 1e-9);
  // after breakage the shear force sits on the residual envelope (Eq. 5: no cohesion)
  EXPECT_NEAR(f.fs_after, f.fn * p.tan_phi1, 1e-6);
}

TEST(NewBond, FailsInShearOnTheHighBranch) {
  const BondParams p = table1_like();
  const double overlap = 3e5 / p.kn; // F_n = 3e5 N > phi_ncr
  const double v = 1e-3, dt = 1e-6;
  const Failure f = shear_to_failure(p, overlap, v, dt);
  ASSERT_EQ(f.mode, BreakMode::Shear);
  const double env = p.phi_s + p.phi_ncr * (p.tan_phi1 - p.tan_phi2) + f.fn * p.tan_phi2;
  EXPECT_LE(f.fs_max_intact, env);
  EXPECT_GT(f.fs_max_intact, env - p.ks * v * dt - 1e-9);
  EXPECT_NEAR(f.fs_after, p.phi_ncr * (p.tan_phi1 - p.tan_phi2) + f.fn * p.tan_phi2, 1e-6);
}

TEST(NewBond, FailsInShearUnderTensionBelowCohesion) {
  const BondParams p = table1_like();
  // Bonded across a gap: tension 0.2e5 N (below phi_nt) held while shearing.
  BondState s;
  const double g0 = 0.0, gap = 0.2e5 / p.kn, v = 1e-3, dt = 1e-6;
  s.aux[0] = g0;
  double fs_max = 0;
  BreakMode mode = BreakMode::None;
  for (int n = 0; n < 1000000 && mode == BreakMode::None; ++n) {
    BondKinematics k = pair_kinematics(-gap, v, 0, dt);
    BondResult r;
    NewBond::compute(k, p, s, true, r);
    if (r.broke != BreakMode::None)
      mode = r.broke;
    else
      fs_max = norm(s.fs);
  }
  ASSERT_EQ(mode, BreakMode::Shear);
  const double env = p.phi_s - 0.2e5 * p.tan_phi1;
  EXPECT_LE(fs_max, env);
  EXPECT_GT(fs_max, env - p.ks * v * dt - 1e-9);
}

TEST(NewBond, BrokenBondSlidesOnTheResidualEnvelope) {
  for (bool single : {false, true}) {
    BondParams p = table1_like();
    p.residual_single_friction = single;
    for (double fn : {1e5, 3e5}) {
      BondState s;
      const double v = 1e-3, dt = 1e-6;
      double fs = 0;
      for (int n = 0; n < 200000; ++n) { // long enough to slide: ks v dt n >> strength
        BondKinematics k = pair_kinematics(fn / p.kn, v, 0, dt);
        BondResult r;
        NewBond::compute(k, p, s, false, r);
        EXPECT_FALSE(r.intact_after);
        fs = norm(s.fs);
      }
      EXPECT_NEAR(fs, new_bond_residual_shear(p, fn), 1e-6 * fn) << "single=" << single;
      // and no tension once separated
      BondKinematics k = pair_kinematics(-1e-6, 0, 0, dt);
      BondResult r;
      NewBond::compute(k, p, s, false, r);
      EXPECT_EQ(norm(r.force), 0.0);
    }
  }
}

TEST(NewBond, InASimulationCrackCountsMatchIntactLoss) {
  Scene sc;
  Material m;
  m.kn = 1e6;
  m.ks = 1e6;
  sc.materials.push_back(m);
  sc.options.gravity = {};
  sc.options.time_step = 2e-6;
  sc.particles.add({0, 0, 0}, 0.01, 2650, 0, 3, {}, {}, kFixedTranslation | kFixedRotation);
  sc.particles.add({0.02, 0, 0}, 0.01, 2650, 0, 3, {1e-3, 0, 0}, {},
                   kFixedTranslation | kFixedRotation);
  BondParams g = table1_like();
  g.kn = 1e6;
  g.ks = 1e6;
  g.phi_nt = 10;
  g.phi_s = 20;
  sc.bond_groups.push_back(g);
  Simulation sim(std::move(sc));
  ASSERT_EQ(sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("new_bond")), 0), 1u);
  for (int n = 0; n < 20000; ++n)
    sim.step();
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BreakMode::Tensile);
  EXPECT_EQ(sim.bonds().intact_count(), 0u);
}

// Two spheres spun in opposite directions about z: pure bending of the cement (no relative
// motion of the contact point). Failure when M R / I reaches sigma_bar.
TEST(ParallelBond, FailsInBendingAtSigmaEqualsMROverI) {
  Scene sc;
  Material m;
  m.kn = 1e6;
  m.ks = 1e6;
  sc.materials.push_back(m);
  sc.options.gravity = {};
  const double w = 0.5; // rad/s each
  sc.particles.add({0, 0, 0}, 0.01, 2650, 0, 3, {}, {0, 0, -w}, kFixedTranslation | kFixedRotation);
  sc.particles.add({0.02, 0, 0}, 0.01, 2650, 0, 3, {}, {0, 0, w},
                   kFixedTranslation | kFixedRotation);
  BondParams g;
  g.name = "pb";
  g.kn = 1e6;
  g.ks = 1e6;
  g.radius_multiplier = 0.5;
  g.kn_bar = 1e10; // Pa/m
  g.ks_bar = 1e10;
  g.sigma_bar = 1e6; // Pa
  g.tau_bar = 1e12;  // shear never governs
  g.kr = calib::parallel_bond_kr(g, 0.01);
  sc.bond_groups.push_back(g);
  sc.options.time_step = 1e-6;
  Simulation sim(std::move(sc));
  ASSERT_EQ(sim.bond_contacts(1e-6, std::uint8_t(bond_model_index("parallel_bond")), 0), 1u);
  const ParallelBondSection c = parallel_bond_section(g, 0.01, 0.01);
  EXPECT_NEAR(c.inertia, std::numbers::pi * std::pow(0.005, 4) / 4, 1e-20);
  double m_max = 0;
  for (int n = 0; n < 2000000 && sim.bonds().intact[0]; ++n) {
    sim.step();
    if (sim.bonds().intact[0]) m_max = std::max(m_max, norm(sim.bonds().state[0].moment));
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BreakMode::Tensile);
  const double m_fail = g.sigma_bar * c.inertia / c.radius;
  const double dm = g.kn_bar * c.inertia * 2 * w * sim.dt(); // one step's moment increment
  EXPECT_LE(m_max, m_fail);
  EXPECT_GT(m_max, m_fail - dm - 1e-15);
  EXPECT_NEAR(sim.cracks()[0].radius, 0.005, 1e-12);
  // the moment acted on the spheres: equal and opposite torques
  EXPECT_NEAR(norm(sim.bonds().state[0].moment), 0.0, 1e-15); // gone with the cement
}

TEST(ParallelBond, TensionFailureAtSigmaBar) {
  BondParams g;
  g.kn = 1e6;
  g.ks = 1e6;
  g.radius_multiplier = 1;
  g.kn_bar = 1e10;
  g.ks_bar = 1e10;
  g.sigma_bar = 1e6;
  g.tau_bar = 1e7;
  const ParallelBondSection c = parallel_bond_section(g, 0.008, 0.008); // pair_kinematics' radii
  BondState s;
  const double v = 1e-4, dt = 1e-6;
  double fmax = 0;
  BreakMode mode = BreakMode::None;
  for (int n = 1; n < 10000000 && mode == BreakMode::None; ++n) {
    BondKinematics k = pair_kinematics(0, 0, v, dt);
    k.gap = v * dt * n;
    BondResult r;
    ParallelBond::compute(k, g, s, true, r);
    if (r.broke != BreakMode::None)
      mode = r.broke;
    else
      fmax = -s.fn;
  }
  EXPECT_EQ(mode, BreakMode::Tensile);
  EXPECT_LE(fmax / c.area, g.sigma_bar);
  EXPECT_GT(fmax / c.area, g.sigma_bar - g.kn_bar * v * dt - 1e-9);
}

TEST(Calibration, Eq6AndEq7) {
  // Sect. 3.2: E_c = 45 GPa, R = 8 mm gives k_n = 1.44e9 N/m (the thesis quotes 1.5e9)
  EXPECT_DOUBLE_EQ(calib::normal_stiffness(45e9, 0.008), 1.44e9);
  EXPECT_DOUBLE_EQ(calib::shear_stiffness(1.44e9, 1.0), 1.44e9);
  EXPECT_DOUBLE_EQ(calib::contact_modulus(1.44e9, 0.008), 45e9);
  EXPECT_DOUBLE_EQ(calib::tensile_strength(1e8, 0.01), 4e4);
  EXPECT_DOUBLE_EQ(calib::shear_strength(2e8, 0.01), 8e4);
  BondParams p;
  calib::apply_eq6_eq7(p, 45e9, 2.0, 1e8, 2e8, 0.01);
  EXPECT_DOUBLE_EQ(p.ks, 2 * p.kn);
}
