// The anisotropy lab's bookkeeping (engine/lab/anisotropy.hpp) on known inputs: K1/K2 and the
// weakest angle (Eqs. II.9-II.10), the Saint-Venant estimate, crack classes, the displacement
// jumps of Eq. II.11 and their files.
#include "bond/bond.hpp"
#include "lab/anisotropy.hpp"
#include "lab/anisotropy_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace rl;

TEST(AnisotropyUnits, StrengthAnisotropyOfAUShape) {
  // q(theta) = 100 - 50 sin^2(2 (theta - 5)): minimum at 50 degrees exactly.
  std::vector<double> th{0, 15, 30, 45, 60, 75, 90}, q;
  for (double t : th) {
    const double s = std::sin(2 * (t - 5) * M_PI / 180);
    q.push_back(100 - 50 * s * s);
  }
  const StrengthAnisotropy a = strength_anisotropy(th, q);
  EXPECT_DOUBLE_EQ(a.k1, q[6] / q[0]); // Eq. II.9
  EXPECT_DOUBLE_EQ(a.q_max, *std::max_element(q.begin(), q.end()));
  EXPECT_DOUBLE_EQ(a.q_min, *std::min_element(q.begin(), q.end()));
  EXPECT_DOUBLE_EQ(a.k2, a.q_max / a.q_min); // Eq. II.10
  EXPECT_EQ(a.theta_min, 45);
  EXPECT_NEAR(a.theta_min_fit, 50, 2.0); // the parabola through 30/45/60
  // A minimum at an end keeps the grid value.
  const StrengthAnisotropy e = strength_anisotropy({0, 45, 90}, {50, 60, 70});
  EXPECT_EQ(e.theta_min, 0);
  EXPECT_EQ(e.theta_min_fit, 0);
  EXPECT_DOUBLE_EQ(e.k1, 70.0 / 50.0);
  // No 0 or 90 degrees: no K1.
  EXPECT_EQ(strength_anisotropy({15, 30}, {1, 2}).k1, 0);
}

TEST(AnisotropyUnits, SaintVenantEstimate) {
  EXPECT_DOUBLE_EQ(saint_venant_modulus(10, 30, 0), 10);
  EXPECT_NEAR(saint_venant_modulus(10, 30, 90), 30, 1e-12);
  EXPECT_NEAR(saint_venant_modulus(10, 30, 45), 2 / (1 / 10.0 + 1 / 30.0), 1e-12); // 15
}

namespace {
Crack crack(BreakMode m, BondFamily f) {
  Crack c{};
  c.mode = m;
  c.family = f;
  return c;
}
} // namespace

TEST(AnisotropyUnits, CrackClasses) {
  std::vector<Crack> c{
      crack(BreakMode::Tensile, BondFamily::Joint), crack(BreakMode::Shear, BondFamily::Joint),
      crack(BreakMode::Shear, BondFamily::Joint), crack(BreakMode::Tensile, BondFamily::Matrix),
      crack(BreakMode::Shear, BondFamily::Matrix)};
  const CrackClasses k = classify_cracks(c);
  EXPECT_EQ(k.tensile_joint, 1u);
  EXPECT_EQ(k.shear_joint, 2u);
  EXPECT_EQ(k.tensile_matrix, 1u);
  EXPECT_EQ(k.shear_matrix, 1u);
  EXPECT_EQ(k.total(), 5u);
  EXPECT_DOUBLE_EQ(k.joint_share(), 0.6);
  EXPECT_DOUBLE_EQ(k.tensile_share(), 0.4);
  EXPECT_EQ(classify_cracks(c, 3).total(), 2u); // from an index (the loading's start)
}

namespace {
// A column of particles 0..n-1 along z bonded in a chain; above z = split the particles move by
// `slip` along x (a sliding plane), the rest by a rigid translation `t`.
struct Chain {
  BondList bonds;
  std::vector<Vec3> from, to;
};
Chain chain(std::size_t n, std::size_t split, const Vec3& t, const Vec3& slip) {
  Chain c;
  for (std::size_t k = 0; k < n; ++k) {
    c.from.push_back({0, 0, double(k)});
    c.to.push_back(c.from.back() + t + (k >= split ? slip : Vec3{}));
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    c.bonds.i.push_back(std::uint32_t(k));
    c.bonds.j.push_back(std::uint32_t(k + 1));
    c.bonds.family.push_back(k + 1 == split ? BondFamily::Joint : BondFamily::Matrix);
    c.bonds.intact.push_back(k + 1 == split ? 0 : 1);
  }
  return c;
}
} // namespace

TEST(AnisotropyUnits, DisplacementJumpsOfARigidMotionAndASlip) {
  // A rigid translation moves no pair apart: every jump is zero.
  Chain r = chain(10, 10, {1, 2, 3}, {});
  const DisplacementJumps z = displacement_jumps(r.bonds, r.from, r.to);
  ASSERT_EQ(z.size(), 9u);
  EXPECT_EQ(z.max, 0);
  for (std::size_t k = 0; k < z.size(); ++k)
    EXPECT_EQ(z.f_coe(k), 0);
  // A slip of 0.5 across the bond 4-5 (the joint): that pair alone jumps, by the slip.
  Chain s = chain(10, 5, {1, 0, 0}, {0.5, 0, 0});
  const DisplacementJumps j = displacement_jumps(s.bonds, s.from, s.to);
  EXPECT_NEAR(j.max, 0.5, 1e-15);
  for (std::size_t k = 0; k < j.size(); ++k)
    EXPECT_NEAR(j.f_coe(k), k == 4 ? 1.0 : 0.0, 1e-15) << k; // Eq. II.11
  EXPECT_EQ(j.median, 0);
  const auto pm = j.particle_max(10, false);
  EXPECT_EQ(pm[4], 1);
  EXPECT_EQ(pm[5], 1);
  EXPECT_EQ(pm[3], 0);
  EXPECT_EQ(j.joint_to_matrix(), 0); // the matrix pairs did not move apart at all
}

TEST(AnisotropyUnits, NinetyNinthPercentileIgnoresOneLooseGrain) {
  // 200 pairs: 199 jump by 1e-3 .. (ramp), one loose grain by 1: F_coe over the maximum squeezes
  // the band into [0, 2e-4], over the 99th percentile it keeps its range.
  BondList b;
  std::vector<Vec3> from, to;
  for (std::size_t k = 0; k < 200; ++k) {
    from.push_back({double(2 * k), 0, 0});
    from.push_back({double(2 * k + 1), 0, 0});
    const double jump = k == 199 ? 1.0 : 1e-3 * double(k + 1) / 199.0;
    to.push_back(from[2 * k]);
    to.push_back(from[2 * k + 1] + Vec3{0, jump, 0});
    b.i.push_back(std::uint32_t(2 * k));
    b.j.push_back(std::uint32_t(2 * k + 1));
    b.family.push_back(BondFamily::Matrix);
    b.intact.push_back(1);
  }
  const DisplacementJumps d = displacement_jumps(b, from, to);
  EXPECT_DOUBLE_EQ(d.max, 1.0);
  EXPECT_NEAR(d.p99, 1e-3 * 198.0 / 199.0, 1e-12); // nearest rank: the 198th of 200
  EXPECT_LT(d.f_coe(198), 1.1e-3);
  EXPECT_NEAR(d.f_coe_p99(198), 1.0, 1e-9);
  EXPECT_EQ(d.f_coe_p99(199), 1.0); // clipped
}

TEST(AnisotropyUnits, SweepTestList) {
  AnisotropyLabSpec s;
  const auto t = anisotropy_tests(s);
  // 7 angles x 5 confinements, then 7 x 4 sigma2 > 20 MPa (sigma2 = 20 is the conventional test).
  EXPECT_EQ(t.size(), 7u * 5 + 7u * 4);
  EXPECT_EQ(t.front().name(), "theta0_s3_1");
  EXPECT_TRUE(t.front().conventional());
  EXPECT_EQ(t.back().name(), "theta90_s3_20_s2_40");
  EXPECT_FALSE(t.back().conventional());
  // The series of a partial sweep: the true triaxial series starts at sigma2 = sigma3.
  std::vector<AnisotropyTestResult> r;
  for (const auto& x : t) {
    AnisotropyTestResult a;
    a.test = x;
    a.status = "done";
    a.peak_q = x.sigma2 + 1e6 * (1 + std::abs(x.theta_deg - 45) / 45);
    a.young_modulus = 1e9 * (1 + x.theta_deg / 90);
    r.push_back(a);
  }
  const AnisotropySweep w = summarise_anisotropy(s, r);
  ASSERT_EQ(w.conventional.size(), 5u);
  ASSERT_EQ(w.true_triaxial.size(), 5u);
  EXPECT_EQ(w.true_triaxial.front().sigma2, 20e6);
  EXPECT_EQ(w.true_triaxial.front().theta.size(), 7u);
  EXPECT_EQ(w.conventional.front().strength.theta_min, 45);
  EXPECT_NEAR(w.conventional.front().young_45_saint_venant, saint_venant_modulus(1e9, 2e9, 45),
              1e-3);
}

TEST(AnisotropyUnits, SpecRefusals) {
  auto valid = [] {
    AnisotropyLabSpec s;
    s.bedding.joint = table_ii2_joint();
    return s;
  };
  EXPECT_NO_THROW(check_anisotropy_spec(valid()));
  auto s = valid();
  s.thetas = {0, 95};
  EXPECT_THROW(check_anisotropy_spec(s), std::exception);
  s = valid();
  s.sigma2_values = {10e6};
  EXPECT_THROW(check_anisotropy_spec(s), std::exception);
  s = valid();
  s.bedding.alpha_deg = 0;
  EXPECT_THROW(check_anisotropy_spec(s), std::exception);
  s = valid();
  s.planes.push_back({true, Vec3{0, 0, 0}, false, {}});
  EXPECT_THROW(check_anisotropy_spec(s), std::exception);
  s = valid();
  s.patches = false;
  EXPECT_THROW(check_anisotropy_spec(s), std::exception); // no joints at all
}

TEST(AnisotropyUnits, QuarterTurnKeepsTheBox) {
  Specimen s;
  s.shape = SpecimenShape::Cuboid;
  s.centre = {1, 2, 3};
  s.half_x = 0.1, s.half_y = 0.2;
  s.pos = {{1.1, 2, 3}, {1, 2.2, 3}};
  s.r = {0.01, 0.01};
  const Specimen t = quarter_turned(s);
  EXPECT_DOUBLE_EQ(t.half_x, 0.2);
  EXPECT_DOUBLE_EQ(t.half_y, 0.1);
  EXPECT_NEAR(t.pos[0].x, 1, 1e-15); // +x -> +y
  EXPECT_NEAR(t.pos[0].y, 2.1, 1e-15);
  EXPECT_NEAR(t.pos[1].x, 0.8, 1e-15); // +y -> -x
  EXPECT_NEAR(t.pos[1].y, 2, 1e-15);
}
