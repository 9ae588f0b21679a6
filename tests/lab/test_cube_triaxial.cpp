// The cube (true triaxial) test of ch. I Sect. 5.3 (Fig. 18) on a reduced cuboid specimen
// (400 spheres of the Fig. 2 grades, square section, H = 2 x width, fixed seed, Table 1
// parameters, 2.5e-7 axial strain per step as the cylinder tests). Measured values are printed;
// docs/TRIAXIAL.md ("Cube (true triaxial)") lists them.
#include "core/error.hpp"
#include "lab/calibration.hpp"
#include "lab/cube_triaxial.hpp"
#include "lab_fixtures.hpp"
#include "scenario/triaxial_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

using namespace rl;

namespace {

const Specimen& small_cube() {
  static const Specimen s = [] {
    SpecimenSpec spec = lab_test::small_spec();
    spec.shape = SpecimenShape::Cuboid;
    return make_specimen(spec);
  }();
  return s;
}

TriaxialSpec table1(double sigma3, double sigma2) {
  TriaxialSpec t;
  t.path = TriaxialPath::TrueTriaxial;
  t.sigma3 = sigma3;
  t.sigma2 = sigma2;
  t.threads = 1;
  t.strain_per_step = 2.5e-7;
  t.bond = lab_test::table1_bond();
  return t;
}

// One run per (sigma3, sigma2), shared by the tests of this file.
const TriaxialOutcome& result(double sigma3, double sigma2) {
  static std::map<std::pair<double, double>, TriaxialOutcome> cache;
  const auto key = std::make_pair(sigma3, sigma2);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  TriaxialOutcome o = run_triaxial(small_cube(), table1(sigma3, sigma2));
  const auto& r = o.summary["triaxial"];
  std::printf(
      "[ lab      ] cube sigma3 %.0f / sigma2 %.0f MPa: peak q %.2f MPa (sigma1 %.2f, "
      "sigma2 %.2f, sigma3 %.2f), b %.3f, Lode %.1f deg, E %.2f GPa, nu %.3f (x %.3f, y "
      "%.3f), cracks %d tensile / %d shear (ramp %d), post-peak %d, lateral servo error "
      "%.4f pre-peak / %.4f loading, unbalanced %.3f, %.1f s\n",
      sigma3 / 1e6, sigma2 / 1e6, r.value("peak_q", 0.0) / 1e6, r.value("peak_sigma1", 0.0) / 1e6,
      r.value("peak_sigma2", 0.0) / 1e6, r.value("peak_sigma3", 0.0) / 1e6, r.value("peak_b", 0.0),
      r.value("peak_lode_angle_deg", 0.0), r.value("young_modulus", 0.0) / 1e9,
      r.value("poisson_ratio", 0.0), r.value("poisson_ratio_x", 0.0),
      r.value("poisson_ratio_y", 0.0), r["cracks"].value("tensile", 0),
      r["cracks"].value("shear", 0), r["setup"].value("sigma2_ramp_cracks", 0),
      r.value("reached_post_peak", false) ? 1 : 0,
      r["lateral_servo_max_deviation"].value("pre_peak", 1.0),
      r["lateral_servo_max_deviation"].value("loading", 1.0),
      r["loading"].value("unbalanced_pre_peak_mean", 0.0), o.summary.value("wall_seconds", 0.0));
  return cache[key] = std::move(o);
}

double peak(double sigma3, double sigma2) {
  return result(sigma3, sigma2).summary["triaxial"].value("peak_q", 0.0);
}

} // namespace

// The thesis' convention (Sect. 5.2): +pi/6 for sigma1 > sigma2 = sigma3, -pi/6 for
// sigma1 = sigma2 > sigma3; the closed form agrees with the invariant definition.
TEST(CubeTriaxial, LodeAngle) {
  const double pi6 = std::numbers::pi / 6;
  EXPECT_NEAR(lode_angle(100, 20, 20), pi6, 1e-12);
  EXPECT_NEAR(lode_angle(100, 100, 20), -pi6, 1e-12);
  EXPECT_NEAR(lode_angle(100, 60, 20), 0, 1e-12);   // b = 1/2
  EXPECT_NEAR(lode_angle(20, 100, 20), pi6, 1e-12); // any order of the arguments
  EXPECT_EQ(lode_angle(30, 30, 30), 0);
  for (double s2 : {25.0, 40.0, 77.0}) {
    // sin 3 theta = (3 sqrt(3) / 2) J3 / J2^(3/2)
    const double p = (100 + s2 + 20) / 3, a = 100 - p, b = s2 - p, c = 20 - p;
    const double J2 = (a * a + b * b + c * c) / 2, J3 = a * b * c;
    EXPECT_NEAR(std::sin(3 * lode_angle(100, s2, 20)),
                1.5 * std::sqrt(3.0) * J3 / std::pow(J2, 1.5), 1e-12);
  }
}

// (a) The four lateral servo walls hold their targets during the axial loading: every wall
// within 3 % of its target up to the peak and 5 % over the whole loading (sampled every record,
// 50 steps), the pair means within 2 % up to the peak; after the sigma2 ramp the y walls and the
// platens start the loading at sigma2 (within the 2 % consolidation tolerance).
TEST(CubeTriaxial, WallStressesHoldTheirTargets) {
  for (double s2 : {20e6, 60e6}) {
    const TriaxialOutcome& o = result(20e6, s2);
    const auto& r = o.summary["triaxial"];
    EXPECT_LT(r["lateral_servo_max_deviation"].value("pre_peak", 1.0), 0.03) << s2;
    EXPECT_LT(r["lateral_servo_max_deviation"].value("loading", 1.0), 0.05) << s2;
    const auto& rec = o.records;
    ASSERT_GT(rec.size(), 10u);
    EXPECT_NEAR(rec[0].sigma2, s2, 0.02 * s2);
    EXPECT_NEAR(rec[0].sigma1, s2, 0.02 * s2);
    EXPECT_NEAR(rec[0].sigma3, 20e6, 0.02 * 20e6);
    const auto pk = std::max_element(rec.begin(), rec.end(),
                                     [](const auto& a, const auto& b) { return a.q < b.q; });
    double e2 = 0, e3 = 0;
    for (auto x = rec.begin(); x <= pk; ++x) {
      e2 = std::max(e2, std::abs(x->sigma2 - s2) / s2);
      e3 = std::max(e3, std::abs(x->sigma3 - 20e6) / 20e6);
    }
    std::printf("[ lab      ] sigma2 %.0f MPa: pair means within %.4f (y) and %.4f (x) before the "
                "peak\n",
                s2 / 1e6, e2, e3);
    EXPECT_LT(e2, 0.02);
    EXPECT_LT(e3, 0.02);
  }
}

// (b) Sect. 5.3, Fig. 20 (the acceptance criterion): at sigma3 = 20 MPa, raising sigma2
// from 20 to 60 MPa raises the peak deviator; b and the Lode angle at the peak follow.
TEST(CubeTriaxial, IntermediateStressRaisesThePeak) {
  EXPECT_GT(peak(20e6, 60e6), peak(20e6, 20e6));
  const auto& lo = result(20e6, 20e6).summary["triaxial"];
  const auto& hi = result(20e6, 60e6).summary["triaxial"];
  EXPECT_TRUE(lo.value("reached_post_peak", false));
  EXPECT_TRUE(hi.value("reached_post_peak", false));
  EXPECT_NEAR(lo.value("peak_b", 1.0), 0.0, 0.02);
  EXPECT_NEAR(lo.value("peak_lode_angle_deg", 0.0), 30.0, 1.0);
  const double b = hi.value("peak_b", 0.0);
  EXPECT_GT(b, 0.0);
  EXPECT_LT(b, 1.0);
  EXPECT_NEAR(
      b, (hi.value("peak_sigma2", 0.0) - hi.value("peak_sigma3", 0.0)) / hi.value("peak_q", 1.0),
      1e-12);
  EXPECT_NEAR(hi.value("peak_lode_angle", 0.0), std::atan((1 - 2 * b) / std::sqrt(3.0)), 1e-12);
  EXPECT_LT(hi.value("peak_lode_angle_deg", 0.0), lo.value("peak_lode_angle_deg", 0.0));
}

// (c) Every crack is one bond less, in the loading and over the whole test (consolidation and
// the sigma2 ramp included).
TEST(CubeTriaxial, CrackCountsEqualTheFallInIntactBonds) {
  for (double s2 : {20e6, 60e6}) {
    const auto& r = result(20e6, s2).summary["triaxial"];
    EXPECT_TRUE(r.value("cracks_equal_intact_loss", false)) << s2;
    const std::size_t cracks =
        r["cracks"].value("tensile", std::size_t(0)) + r["cracks"].value("shear", std::size_t(0));
    EXPECT_GT(cracks, 0u);
    EXPECT_EQ(cracks,
              r.value("bonds_initial", std::size_t(0)) - r.value("bonds_intact", std::size_t(0)));
    const std::size_t before = r["setup"].value("consolidation_cracks", std::size_t(0)) +
                               r["setup"].value("sigma2_ramp_cracks", std::size_t(0));
    EXPECT_EQ(cracks + before,
              small_cube().bond_i.size() - r.value("bonds_intact", std::size_t(0)));
  }
}

// (d) Sect. 5.3, Fig. 19: with sigma2 = sigma3 the cube and the cylinder carry the same overall
// stresses and the thesis finds the specimen shape negligible. Elastic check, unbreakable bonds,
// sigma3 = 5 MPa, E_c = 20 GPa (Eq. 6), to 3e-3 axial strain. At 400 spheres one packing's E
// scatters by about +-25 % from seed to seed (cylinders: 7.0-12.7 GPa over seeds 1-3), so one
// pair of specimens says little: the means over three packings of each shape are compared, E
// within 15 % and nu within 0.04 (the standard errors of the means are printed; measured: E ratio
// 0.99, nu 0.141 cube vs 0.165 cylinder, i.e. 1.5 standard errors of the difference).
TEST(CubeTriaxial, ElasticModuliMatchTheCylinder) {
  double E[2][3], nu[2][3];
  const std::uint64_t seeds[3] = {lab_test::small_spec().seed, 1, 2};
  for (int cube = 0; cube < 2; ++cube)
    for (int k = 0; k < 3; ++k) {
      SpecimenSpec sp = lab_test::small_spec();
      sp.seed = seeds[k];
      if (cube) sp.shape = SpecimenShape::Cuboid;
      const Specimen s =
          k == 0 ? (cube ? small_cube() : lab_test::small_cylinder()) : make_specimen(sp);
      TriaxialSpec t = table1(5e6, 5e6);
      t.path = cube ? TriaxialPath::TrueTriaxial : TriaxialPath::Compression;
      t.bond.kn = t.bond.ks = calib::normal_stiffness(20e9, s.mean_radius());
      t.bond.phi_nt = t.bond.phi_s = 1e12; // no breakage: the elastic response only
      t.max_strain = 3e-3;
      t.record_every = 20;
      const auto o = run_triaxial(s, t);
      const auto& r = o.summary["triaxial"];
      E[cube][k] = r.value("young_modulus", 0.0);
      nu[cube][k] = r.value("poisson_ratio", 0.0);
      EXPECT_EQ(r["cracks"].value("tensile", -1) + r["cracks"].value("shear", -1), 0);
      std::printf("[ lab      ] elastic %s seed %llu: E %.2f GPa, nu %.3f\n",
                  cube ? "cube    " : "cylinder", (unsigned long long)seeds[k], E[cube][k] / 1e9,
                  nu[cube][k]);
    }
  auto mean = [](const double* x) { return (x[0] + x[1] + x[2]) / 3; };
  auto se = [&](const double* x) {
    const double m = mean(x);
    double v = 0;
    for (int k = 0; k < 3; ++k)
      v += (x[k] - m) * (x[k] - m);
    return std::sqrt(v / 2 / 3);
  };
  std::printf("[ lab      ] elastic means: E cylinder %.2f +- %.2f, cube %.2f +- %.2f GPa (ratio "
              "%.3f); nu cylinder %.3f +- %.3f, cube %.3f +- %.3f\n",
              mean(E[0]) / 1e9, se(E[0]) / 1e9, mean(E[1]) / 1e9, se(E[1]) / 1e9,
              mean(E[1]) / mean(E[0]), mean(nu[0]), se(nu[0]), mean(nu[1]), se(nu[1]));
  EXPECT_NEAR(mean(E[1]) / mean(E[0]), 1.0, 0.15);
  EXPECT_NEAR(mean(nu[1]), mean(nu[0]), 0.04);
}

// Sect. 5.2 on the cube: lateral extension keeps the mean stress (both lateral pairs follow
// (3 p0 - sigma1) / 2) and stays on the compression meridian (Lode angle +pi/6: the two lateral
// stresses equal within the servo error). From 100 MPa, not the thesis' 60: this specimen is
// stronger than the thesis' and from 60 MPa the path ends (sigma3 = 0) before it fails.
TEST(CubeTriaxial, LateralExtensionKeepsTheMeanStress) {
  TriaxialSpec t = table1(100e6, 0);
  t.path = TriaxialPath::LateralExtension;
  t.max_strain = 0.015;
  const auto o = run_triaxial(small_cube(), t);
  const auto& r = o.summary["triaxial"];
  std::printf("[ lab      ] cube lateral extension: peak q %.1f MPa (sigma1 %.1f, sigma2 %.1f, "
              "sigma3 %.1f MPa), mean stress within %.2f %%, Lode %.2f deg, %.1f s\n",
              r.value("peak_q", 0.0) / 1e6, r.value("peak_sigma1", 0.0) / 1e6,
              r.value("peak_sigma2", 0.0) / 1e6, r.value("peak_sigma3", 0.0) / 1e6,
              100 * r.value("mean_stress_max_deviation", 1.0), r.value("peak_lode_angle_deg", 0.0),
              o.summary.value("wall_seconds", 0.0));
  EXPECT_LT(r.value("mean_stress_max_deviation", 1.0), 0.02);
  EXPECT_GT(r.value("peak_q", 0.0), 0.0);
  EXPECT_NEAR(r.value("peak_lode_angle_deg", 0.0), 30.0, 1.0);
  EXPECT_TRUE(r.value("cracks_equal_intact_loss", false));
  EXPECT_FALSE(r.value("path_limit_reached", true));
}

// Wrong shape/path combinations stop before any work (the specimens here are empty).
TEST(CubeTriaxial, PathNeedsItsShape) {
  Specimen cylinder, cube;
  cube.shape = SpecimenShape::Cuboid;
  EXPECT_THROW(run_triaxial(cylinder, table1(20e6, 40e6)), SceneError);
  TriaxialSpec t = table1(0, 0);
  t.path = TriaxialPath::Uniaxial;
  EXPECT_THROW(run_triaxial(cube, t), SceneError);
  EXPECT_THROW(run_triaxial(cube, table1(40e6, 20e6)), SceneError); // sigma2 < sigma3
}

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_triaxial_scenario(text, "bad.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(CubeTriaxial, ScenarioKeys) {
  const TriaxialScenario s = load_triaxial_scenario(ROCKLAB_SAMPLES "/triaxial/cube_reduced.toml");
  EXPECT_EQ(s.test.path, TriaxialPath::TrueTriaxial);
  EXPECT_EQ(s.specimen.shape, SpecimenShape::Cuboid);
  EXPECT_EQ(s.test.sigma3, 20e6);
  EXPECT_EQ(s.test.sigma2, 40e6);
  EXPECT_EQ(s.sigma2_values.size(), 5u);
  const TriaxialScenario f =
      load_triaxial_scenario(ROCKLAB_SAMPLES "/triaxial/cube_table1_s2_60.toml");
  EXPECT_EQ(f.test.sigma2, 60e6);
  EXPECT_EQ(f.specimen.count, 20000u);
  const std::string cube = "[specimen]\nshape = \"cuboid\"\ncount = 10\n[bond]\n[test]\n";
  EXPECT_EQ(error_of("[specimen]\ncount = 10\n[bond]\n[test]\nsigma2 = 3e7\n")
                .rfind("bad.toml:5: 'sigma2' in [test] needs path = \"true_triaxial\"", 0),
            0u);
  EXPECT_EQ(
      error_of("[specimen]\ncount = 10\n[bond]\n[test]\npath = \"true_triaxial\"\n")
          .rfind("bad.toml:5: path = \"true_triaxial\" in [test] needs shape = \"cuboid\"", 0),
      0u);
  EXPECT_EQ(error_of(cube + "path = \"true_triaxial\"\nsigma3 = 2e7\nsigma2 = 1e7\n")
                .rfind("bad.toml:8: 'sigma2' in [test] must be >= sigma3", 0),
            0u);
  EXPECT_EQ(error_of(cube + "path = \"true_triaxial\"\nsigma3 = 2e7\nsigma2_values = [3e7, 1e7]\n")
                .rfind("bad.toml:8: 'sigma2_values' in [test] must be >= sigma3", 0),
            0u);
  EXPECT_EQ(error_of(cube + "path = \"true_triaxial\"\nsigma2_values = 3e7\n")
                .rfind("bad.toml:7: 'sigma2_values' in [test] must be a non-empty array", 0),
            0u);
  EXPECT_EQ(error_of(cube + "path = \"true_triaxial\"\nramp_steps = -1\n")
                .rfind("bad.toml:7: 'ramp_steps' in [test] must be >= 0", 0),
            0u);
  EXPECT_EQ(
      error_of(cube + "path = \"uniaxial\"\n")
          .rfind("bad.toml:6: path = \"uniaxial\" in [test] drives cylinder specimens only", 0),
      0u);
}
