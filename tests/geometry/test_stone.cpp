// The MIT-licensed scanned stone (samples/stones/low_res_AAA.ply, see NOTICE.md beside it).
#include "geometry/mesh/import.hpp"
#include "geometry/reconstruct.hpp"
#include "shapes.hpp"

#include <gtest/gtest.h>

using namespace rl::geom;
using namespace rl::geom::test;

namespace {
const Reconstruction& stone15() {
  static const Reconstruction r = [] {
    ReconstructOptions o;
    o.degree = 15;
    return reconstruct(stone_path(), o);
  }();
  return r;
}
} // namespace

TEST(Stone, LoadsCleanAndClosed) {
  const Reconstruction& r = stone15();
  EXPECT_TRUE(r.mesh_report.closed);
  EXPECT_EQ(r.mesh_report.genus, 0);
  EXPECT_EQ(r.mesh_report.self_intersections, 0u);
  // NOTICE.md: about 0.200 x 0.107 x 0.131 m and 1.116e-3 m^3.
  EXPECT_NEAR(r.mesh_mass.volume, 1.116e-3, 0.005e-3);
}

TEST(Stone, NearlyStarShapedFittedOnItsOuterEnvelope) {
  const Reconstruction& r = stone15();
  // Not strictly star-shaped: a crumb-sized overhang makes a few rays cross three times.
  EXPECT_FALSE(r.star.star_shaped);
  EXPECT_GT(r.star.multi_hit_rays, 0u);
  EXPECT_LT(r.star.multi_hit_share, 1e-3);
  EXPECT_LT(r.star.max_fold_depth, 0.02 * std::cbrt(r.mesh_mass.volume));
  EXPECT_TRUE(r.radial_envelope);
  EXPECT_EQ(r.model.kind, ShKind::Radial);
}

TEST(Stone, Degree15VolumeWithinTargetAndBeatsVertexLeastSquares) {
  const Reconstruction& r = stone15();
  EXPECT_LT(std::abs(r.quality.dV), 5e-4);
  ASSERT_FALSE(r.comparison.empty());
  EXPECT_LT(std::abs(r.quality.dV), std::abs(r.comparison[0].dV));
  // Area and RMS at degree 15 miss the orientation targets on this coarse scan (-1.6%, 5.9e-3):
  // the quadrature projection is the L2-optimal degree-15 radial surface, so no degree-15
  // radial fit has a smaller RMS. They are checked where they are met, at degree 20, below.
}

TEST(Stone, Degree20MeetsAreaAndRmsTargets) {
  ReconstructOptions o;
  o.degree = 20;
  o.compare = false;
  const Reconstruction r = reconstruct(stone_path(), o);
  EXPECT_LT(std::abs(r.quality.dV), 5e-4);
  EXPECT_LT(std::abs(r.quality.dA), 1.5e-2);
  EXPECT_LT(r.quality.rms_rel, 5e-3);
}

TEST(Stone, MassAndInertiaOfTheShBodyMatchTheMesh) {
  const Reconstruction& r = stone15();
  EXPECT_LT(std::abs(r.sh_mass.volume / r.mesh_mass.volume - 1), 5e-3);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(r.sh_mass.principal_moments[k] / r.mesh_mass.principal_moments[k] - 1), 5e-3)
        << k;
  EXPECT_LT(r.sh_mass.centroid.norm(), 1e-3 * std::cbrt(r.mesh_mass.volume));
}

TEST(Stone, CompactClumpTargets) {
  const Body body(stone15().model);
  const auto s = compact_clump(body, {});
  const FillMetrics m = fill_metrics(body, s);
  EXPECT_LE(s.size(), 100u);
  EXPECT_GE(m.covered_fraction, 0.90);
  EXPECT_LE(m.mean_gap, 1e-3);
}

TEST(ExtendedStone, BlockDirectoryIsComplete) {
  const std::string dir = temp_path("stone_block");
  const nlohmann::json rep = write_block(stone15().model, dir);
  for (const char* f : {"block.json", "coefficients.json", "sh_surface.stl", "clump_spheres.csv",
                        "packed_spheres.csv"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / f)) << f;
  EXPECT_NEAR(rep["block"]["volume"].get<double>(), stone15().sh_mass.volume, 1e-12);
  EXPECT_GT(rep["packed"]["spheres"].get<int>(), 100);
}
