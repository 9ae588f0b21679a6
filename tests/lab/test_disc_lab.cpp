// The 2D calibration tests of ch. III Sect. 3.1 on a reduced disc specimen (40 x 80 mm, about 480
// discs): uniaxial compression and direct tension.
#include "disc_fixtures.hpp"

#include "core/error.hpp"
#include "lab/disc_lab.hpp"

#include <gtest/gtest.h>

using namespace rl;

namespace {
DiscTestSpec disc_spec(DiscTestKind kind, const BondParams& b) {
  DiscTestSpec d;
  d.kind = kind;
  d.lab.bond = b;
  d.lab.grain_friction = 0.5;
  d.lab.strain_per_step = 2e-7;
  d.lab.post_peak_strain = kind == DiscTestKind::Tension ? 2e-4 : 1e-3;
  d.lab.threads = 1;
  return d;
}
double get(const TriaxialOutcome& o, const char* key) {
  return o.summary["disc_test"][key].get<double>();
}
} // namespace

// Elastic discs (unbreakable bonds): the modulus is linear in the contact stiffness (E ~ k_n / t
// for discs of unit thickness t: the reason Table III.1's k_n cannot give 27 GPa, spec §6). The
// tension modulus is printed, not asserted: it is 10-15 % above the compression one on this
// specimen (the held rows are rigid, the platens seat on unbonded contacts).
TEST(DiscLab, ModulusIsLinearInKn) {
  const Specimen& s = disc_test::small_rectangle();
  BondParams b = disc_test::ch3_bond(2e10);
  b.phi_nt = b.phi_s = 1e30;
  DiscTestSpec c = disc_spec(DiscTestKind::Compression, b);
  c.lab.max_strain = 2e-3; // past the platens' seating and the start-up transient
  DiscTestSpec t = disc_spec(DiscTestKind::Tension, b);
  t.lab.max_strain = 2e-3;
  const double e1 = get(run_disc_test(s, c), "young_modulus");
  const double et = get(run_disc_test(s, t), "young_modulus");
  c.lab.bond.kn *= 2, c.lab.bond.ks *= 2;
  const double e2 = get(run_disc_test(s, c), "young_modulus");
  std::printf("E = %.4g GPa (k_n 2e10), %.4g GPa (4e10); tension %.4g GPa\n", e1 / 1e9, e2 / 1e9,
              et / 1e9);
  EXPECT_NEAR(e2 / e1, 2.0, 0.02);
  // Table III.1's k_n = 7.6e8 N/m would give E = e1 x 7.6e8 / 2e10 ~ 0.6-0.8 GPa.
  EXPECT_LT(e1 * 7.6e8 / 2e10, 1.5e9);
}

// Failing tests: compression stronger than tension by the factor of bonded-disc rocks (the
// thesis: 78.6 / 20.3 = 3.9), direct tension breaks bonds in tension only, and both reach the
// post-peak stop.
TEST(DiscLab, UniaxialCompressionAndDirectTension) {
  const Specimen& s = disc_test::small_rectangle();
  const auto c =
      run_disc_test(s, disc_spec(DiscTestKind::Compression, disc_test::calibrated_bond()));
  const auto t = run_disc_test(s, disc_spec(DiscTestKind::Tension, disc_test::calibrated_bond()));
  const auto& rc = c.summary["disc_test"];
  const auto& rt = t.summary["disc_test"];
  std::printf("UCS %.2f MPa, E %.2f GPa, nu %.3f, cracks %d/%d | sigma_t %.2f MPa, E %.2f GPa, "
              "cracks %d/%d\n",
              get(c, "ucs") / 1e6, get(c, "young_modulus") / 1e9, get(c, "poisson_ratio"),
              rc["cracks"]["tensile"].get<int>(), rc["cracks"]["shear"].get<int>(),
              get(t, "tensile_strength") / 1e6, get(t, "young_modulus") / 1e9,
              rt["cracks"]["tensile"].get<int>(), rt["cracks"]["shear"].get<int>());
  EXPECT_TRUE(rc["reached_post_peak"].get<bool>());
  EXPECT_TRUE(rt["reached_post_peak"].get<bool>());
  const double ratio = get(c, "ucs") / get(t, "tensile_strength");
  EXPECT_GT(ratio, 2.5);
  EXPECT_LT(ratio, 8.0);
  EXPECT_GT(rt["cracks"]["tensile_share"].get<double>(), 0.9);
  EXPECT_GT(get(c, "poisson_ratio"), 0.05);
  EXPECT_LT(get(c, "poisson_ratio"), 0.35);
  EXPECT_EQ(rc["cracks_equal_intact_loss"].get<bool>(), true);
}

TEST(DiscLab, RefusesA3DOrBoredSpecimen) {
  Specimen cyl;
  cyl.shape = SpecimenShape::Cylinder;
  EXPECT_THROW(run_disc_test(cyl, disc_spec(DiscTestKind::Compression, disc_test::ch3_bond())),
               SceneError);
  Specimen bored = disc_test::small_rectangle();
  bored.bore_radius = 5e-3;
  EXPECT_THROW(run_disc_test(bored, disc_spec(DiscTestKind::Tension, disc_test::ch3_bond())),
               SceneError);
}
