// The smooth joint of ch. II (Sect. 2.3, Eqs. II.3-II.5) on two spheres whose centre line lies
// at 45 deg to the joint normal: motion in the joint plane is pure shear (no normal force, where
// a centre-line bond would see compression), the peak is exactly on the bilinear envelope
// (Eq. II.4) at several normal forces on both branches and in tension, the tensile cut-off is
// -phi_t (Eq. II.3), the broken joint slides on F_n tan phi_r (Eq. II.5) with its grains
// overlapping beyond the engine's exploding-overlap limit, without rolling torque, and is handed
// back to the contact law once the grains have slid off each other. A joint squeezed through
// along its normal is still stopped as an exploding overlap. Energy closes on a free pair.
#include "bond/bond_registry.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace rl;

namespace {

constexpr double kR = 1e-3; // m, both spheres

BondParams joint_params() {
  BondParams p; // Table II.2's smooth joint, N and N/m
  p.name = "joint";
  p.kn = 8.0e8;
  p.ks = 4.0e8;
  p.tan_phi1 = 1.3;
  p.tan_phi2 = 0.6;
  p.phi_nt = 0.42e4;
  p.phi_s = 0.73e4;
  p.phi_ncr = 1.5e5;
  p.tan_phi_r = 0.05;
  p.joint_normal = {0, 0, 1};
  return p;
}

// A pair driven through its centre vector d(t) = x_j - x_i (no spin): the kinematics the engine
// hands a bond model.
struct DrivenPair {
  BondParams p = joint_params();
  BondState s;
  Vec3 d;
  double dt = 1e-8;
  explicit DrivenPair(Vec3 d0) : d(d0) {}
  BondResult move(const Vec3& v, bool intact) {
    d += v * dt; // positions at t from the half-step velocity, as the leapfrog
    BondKinematics k{};
    const double L = norm(d);
    k.n = d / L;
    k.gap = L - 2 * kR;
    k.v_rel = k.v_rel_now = v;
    k.ri = k.rj = kR;
    k.m_eff = 1e-5;
    k.dt = dt;
    BondResult r;
    r.overlap = -k.gap;
    SmoothJoint::compute(k, p, s, intact, r);
    return r;
  }
};

// The centre line at 45 deg to the joint normal z, touching.
Vec3 oblique() {
  return Vec3{1, 0, 1} * (2 * kR / std::sqrt(2.0));
}

struct Peak {
  BreakMode mode = BreakMode::None;
  double fn = 0, fs_max = 0, fs_after = 0;
};

// Loads the joint along its normal to `fn` (compression positive), then shears it along +y in
// its plane until it fails.
Peak shear_at(double fn, double v = 0.05) {
  DrivenPair pr(oblique());
  const double un = -fn / pr.p.kn;
  pr.move({0, 0, un / pr.dt}, true); // the normal displacement along n in one step
  Peak out;
  for (int n = 0; n < 10000000; ++n) {
    const BondResult r = pr.move({0, v, 0}, true);
    if (r.broke != BreakMode::None) {
      out.mode = r.broke;
      out.fs_after = norm(pr.s.fs);
      return out;
    }
    out.fn = pr.s.fn;
    out.fs_max = norm(pr.s.fs);
  }
  return out;
}

Scene two_spheres(const Vec3& xj, const BondParams& p, std::uint8_t flags) {
  Scene s;
  Material m;
  m.name = "grain";
  m.kn = 1e8;
  m.ks = 5e7;
  m.friction = 0.5;
  s.materials.push_back(m);
  s.options.gravity = {};
  s.particles.add({0, 0, 0}, kR, 2650, 0, 3, {}, {}, flags);
  s.particles.add(xj, kR, 2650, 0, 3, {}, {}, flags);
  s.bond_groups.push_back(p);
  BondList& B = s.bonds;
  B.i.push_back(0);
  B.j.push_back(1);
  B.model.push_back(std::uint8_t(bond_model_index("smooth_joint")));
  B.group.push_back(0);
  B.family.push_back(BondFamily::Joint);
  B.intact.push_back(1);
  B.state.push_back({});
  return s;
}

} // namespace

TEST(SmoothJoint, IsRegisteredAndRefusesAZeroNormal) {
  ASSERT_GE(bond_model_index("smooth_joint"), 0);
  BondParams p = joint_params();
  p.joint_normal = {0, 0, 0};
  try {
    Simulation sim(two_spheres(oblique(), p, kFixedTranslation));
    FAIL() << "a zero-length joint normal was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("joint_normal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'joint'"), std::string::npos) << e.what();
  }
}

// Motion in the joint plane: pure shear. Along x the centre distance changes (a bond along the
// centre line would be compressed); the joint sees F_n = 0 and a shear force k_s u_s in the
// plane, applied at the contact point (the intact joint: lever-arm torques, no bending moment).
TEST(SmoothJoint, MotionInTheJointPlaneIsPureShear) {
  Scene sc = two_spheres(oblique(), joint_params(), kFixedTranslation | kFixedRotation);
  sc.particles.vel[1] = {-0.04, 0.016, 0}; // m/s, in the plane z = const
  sc.options.time_step = 1e-8;
  Simulation sim(std::move(sc));
  const Vec3 x0 = sim.particles().pos[1], v{-0.04, 0.016, 0};
  const double ks = joint_params().ks;
  double dist_change = 0;
  for (int k = 1; k <= 5000; ++k) {
    sim.step();
    const BondState& s = sim.bonds().state[0];
    ASSERT_NEAR(s.fn, 0.0, 1e-6) << k; // N; a centre-line bond: k_n x the distance change
    const Vec3 f = sim.bonds().force[0];
    ASSERT_NEAR(f.z, 0.0, 1e-6);
    // incremental shear, k steps of -k_s v dt (the displacement after the step's move)
    const Vec3 us = sim.particles().pos[1] - x0;
    ASSERT_NEAR(norm(us - v * (k * 1e-8)), 0.0, 1e-15);
    ASSERT_NEAR(f.x, -ks * us.x, 1e-9 * ks * norm(us) + 1e-9) << k;
    ASSERT_NEAR(f.y, -ks * us.y, 1e-9 * ks * norm(us) + 1e-9) << k;
    // the intact joint acts at the contact point: the lever-arm torques of its force
    const Vec3 d = sim.particles().pos[1] - sim.particles().pos[0];
    const double lj = kR + 0.5 * (norm(d) - 2 * kR);
    const Vec3 tj = cross(d * (-lj / norm(d)), f);
    ASSERT_NEAR(norm(sim.bonds().torque_j[0] - tj), 0.0, 1e-9 * (norm(tj) + 1e-12));
    ASSERT_NEAR(norm(sim.bonds().torque_i[0] - tj), 0.0, 1e-9 * (norm(tj) + 1e-12));
    dist_change = norm(sim.particles().pos[1] - sim.particles().pos[0]) - 2 * kR;
  }
  // It moved towards i's axis: the centre distance fell by 1.4 um (a centre-line bond would
  // carry k_n x that, ~1 kN), the joint carries no normal force.
  EXPECT_LT(dist_change, -1e-6);
}

// Eq. II.4 at several normal forces: in tension above the cut-off, on the first branch (F_n <=
// phi_cr) and on the second (F_n > phi_cr, tan phi2 < tan phi1). The peak is reached within one
// step's shear increment k_s v dt; the broken joint keeps F_n tan phi_r (Eq. II.5).
TEST(SmoothJoint, PeakAndResidualAreOnEqsII4AndII5) {
  const BondParams p = joint_params();
  const double step = p.ks * 0.05 * 1e-8; // shear force increment per step
  for (double fn : {-0.5 * p.phi_nt, 0.0, 0.4e5, p.phi_ncr, 2.0e5, 3.5e5}) {
    const Peak pk = shear_at(fn);
    ASSERT_EQ(pk.mode, BreakMode::Shear) << fn;
    EXPECT_NEAR(pk.fn, fn, 1e-6 * (std::abs(fn) + 1)) << fn;
    const double env = fn <= p.phi_ncr
                           ? p.phi_s + fn * p.tan_phi1
                           : p.phi_s + p.phi_ncr * (p.tan_phi1 - p.tan_phi2) + fn * p.tan_phi2;
    EXPECT_LE(pk.fs_max, env) << fn;
    EXPECT_GT(pk.fs_max, env - step - 1e-9) << fn;
    EXPECT_NEAR(pk.fs_after, std::max(fn, 0.0) * p.tan_phi_r, 1e-6) << fn; // Eq. II.5
  }
}

// Eq. II.3 read as the tension cut-off F_n < -phi_t: pulled apart along its normal the joint
// fails in tension within one step's increment k_n v dt of -phi_t, and then carries nothing.
TEST(SmoothJoint, FailsInTensionAtMinusPhiT) {
  DrivenPair pr(oblique());
  const double v = 0.05;
  double max_tension = 0;
  BreakMode mode = BreakMode::None;
  for (int n = 0; n < 10000000 && mode == BreakMode::None; ++n) {
    const BondResult r = pr.move({0, 0, v}, true);
    if (r.broke != BreakMode::None)
      mode = r.broke;
    else
      max_tension = -pr.s.fn;
  }
  EXPECT_EQ(mode, BreakMode::Tensile);
  EXPECT_LE(max_tension, pr.p.phi_nt);
  EXPECT_GT(max_tension, pr.p.phi_nt - pr.p.kn * v * pr.dt - 1e-9);
  const BondResult r = pr.move({0, 0, v}, false);
  EXPECT_EQ(norm(r.force), 0.0);
}

// After failure in compression the pair slides along the joint plane past each other: the normal
// force stays k_n u_n along n (no dilation), the shear force is F_n tan phi_r against the motion,
// no torque acts on either sphere, and the spheres overlap by up to 0.59 r, beyond the engine's
// exploding-overlap limit (0.5 r), without the run being stopped. Once they have slid off each
// other (in-plane distance >= r_i + r_j, no overlap) the pair is an ordinary contact again.
TEST(SmoothJoint, BrokenJointSlidesPastWithOverlapAndNoRollingTorque) {
  const double a = 2 * kR / std::sqrt(2.0);
  Scene sc = two_spheres({-a, 0, a}, joint_params(), kFixedTranslation | kFixedRotation);
  sc.options.time_step = 1e-8;
  Simulation sim(std::move(sc));
  const double fn = 1e5, delta = fn / joint_params().kn;
  auto& P = sim.particles();
  // 1: compress along n to F_n = 1e5 N, in 1000 steps
  P.vel[1] = {0, 0, -delta / (1000 * 1e-8)};
  sim.run_steps(1000);
  P.vel[1] = {};
  sim.step();
  ASSERT_NEAR(sim.bonds().state[0].fn, fn, 1e-3 * fn);
  // 2: shear along +x (towards i's axis) until it fails, then on past i
  const double v = 10.0; // m/s: 1e-7 m per step (prescribed)
  P.vel[1] = {v, 0, 0};
  double max_overlap = 0;
  bool handed_back = false;
  std::uint64_t k = 0;
  for (; k < 400000 && !handed_back; ++k) {
    const bool was_intact = sim.bonds().intact[0] != 0;
    sim.step(); // throws if the overlap check ignored the joint
    const double gap = norm(P.pos[1] - P.pos[0]) - 2 * kR;
    max_overlap = std::max(max_overlap, -gap);
    handed_back = sim.bonds().state[0].aux[2] == kJointHandedBack;
    // the step it breaks in acts as the intact joint did, at the contact point
    if (was_intact || handed_back) continue;
    const Vec3 f = sim.bonds().force[0]; // on j
    ASSERT_NEAR(f.z, fn, 1e-6 * fn) << k;
    ASSERT_NEAR(f.x, -fn * joint_params().tan_phi_r, 1e-6 * fn) << k; // sliding friction
    ASSERT_NEAR(f.y, 0.0, 1e-9);
    ASSERT_EQ(norm(sim.bonds().torque_i[0]), 0.0);
    ASSERT_EQ(norm(sim.bonds().torque_j[0]), 0.0);
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, BreakMode::Shear);
  EXPECT_EQ(sim.cracks()[0].family, BondFamily::Joint);
  EXPECT_NEAR(sim.cracks()[0].normal.z, 1.0, 1e-12); // the joint normal, not the centre line
  EXPECT_GT(max_overlap, 0.55 * kR);                 // slid past: deep overlap, run not stopped
  ASSERT_TRUE(handed_back);
  // handed back where the in-plane distance reached 2 r: x_j - x_i = 2 r (within one step)
  EXPECT_NEAR(P.pos[1].x, 2 * kR, 2 * v * 1e-8);
  EXPECT_GT(norm(P.pos[1] - P.pos[0]), 2 * kR);
  EXPECT_EQ(norm(sim.bonds().force[0]), 0.0);
  // from now on a centre-line contact: pushed back onto i it is compressed along the centre line
  P.vel[1] = (P.pos[0] - P.pos[1]) * (5.0 / norm(P.pos[0] - P.pos[1])); // 5 m/s
  sim.run_steps(10000); // 0.5 mm: the spheres, 0.38 r apart, overlap by 0.12 r
  const Vec3 f = sim.bonds().force[0], c = (P.pos[1] - P.pos[0]) / norm(P.pos[1] - P.pos[0]);
  EXPECT_GT(dot(f, c), 0.0);
  EXPECT_NEAR(norm(f - c * dot(f, c)), 0.0, 1e-6 * norm(f));
}

// A real blow-up is still caught: a joint squeezed through along its own normal (a far too
// soft joint for the load) stops the run as an exploding overlap, naming the model.
TEST(SmoothJoint, SqueezedThroughAlongItsNormalIsStillAnExplodingOverlap) {
  BondParams p = joint_params();
  p.phi_nt = p.phi_s = 1e30; // unbreakable
  Scene sc = two_spheres({0, 0, 2 * kR}, p, kFixedTranslation | kFixedRotation);
  sc.particles.vel[1] = {0, 0, -50.0};
  sc.options.time_step = 1e-8;
  Simulation sim(std::move(sc));
  try {
    sim.run_steps(2000); // 1 mm of approach: overlap 0.5 r after 1000 steps
    FAIL() << "no exploding overlap";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("exploding overlap"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("smooth_joint"), std::string::npos) << e.what();
    EXPECT_GT(sim.steps(), 990u);
    EXPECT_LT(sim.steps(), 1010u);
  }
}

// A free pair joined by an intact joint at 45 deg, launched with a relative velocity: no damping,
// so the ledger (kinetic + strain) is constant without drift, and linear and angular momentum
// (about the origin, spins included) are conserved: the joint acts at the contact point.
TEST(SmoothJoint, FreePairConservesEnergyAndMomentum) {
  Scene sc = two_spheres(oblique(), joint_params(), 0);
  sc.particles.vel[1] = {0.3, -0.2, 0.5};
  sc.options.safety_factor = 0.2;
  Simulation sim(std::move(sc));
  sim.step();
  const double e0 = sim.ledger().total();
  // The leapfrog's energy oscillates by O((omega dt)^2) within a period (omega dt = 0.25 here)
  // and does not drift: compare the means of the first and the last 2,000 steps (~80 periods).
  double emax = 0, dev = 0, first = 0, last = 0;
  const int n = 40000, w = 2000;
  for (int k = 0; k < n; ++k) {
    sim.step();
    const double e = sim.ledger().total();
    emax = std::max(emax, sim.ledger().strain);
    dev = std::max(dev, std::abs(e - e0) / e0);
    if (k < w) first += e / w;
    if (k >= n - w) last += e / w;
  }
  std::printf("[ joint    ] free pair: energy swing %.2e, drift %.2e of the total\n", dev,
              (last - first) / e0);
  EXPECT_GT(emax, 0.1 * e0);
  EXPECT_LT(dev, 0.02);
  EXPECT_NEAR(last, first, 1e-4 * e0);
  const auto& P = sim.particles();
  const Vec3 p = P.vel[0] * P.mass[0] + P.vel[1] * P.mass[1];
  EXPECT_NEAR(norm(p - Vec3{0.3, -0.2, 0.5} * P.mass[1]), 0.0, 1e-12 * P.mass[1]);
  // L = sum m x(t) x v(t) + I w(t), with the velocities synchronised to the positions
  auto L = [&] {
    Vec3 l{};
    for (std::size_t i = 0; i < 2; ++i)
      l += cross(P.pos[i], sim.velocity(i)) * P.mass[i] + sim.angular_velocity(i) * P.inertia[i];
    return l;
  };
  const Vec3 L0 = cross(oblique(), Vec3{0.3, -0.2, 0.5}) * P.mass[1];
  double spin = 0;
  for (std::size_t i = 0; i < 2; ++i)
    spin = std::max(spin, norm(P.omega[i]));
  std::printf("[ joint    ] free pair: |L - L0| / |L0| = %.2e, spin up to %.3g rad/s\n",
              norm(L() - L0) / norm(L0), spin);
  EXPECT_LT(norm(L() - L0), 1e-3 * norm(L0));
}
