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

TEST(Stone, Degree15WithinTargets) {
  const Reconstruction& r = stone15();
  ASSERT_TRUE(r.star.star_shaped) << r.star.multi_hit_rays << " multi-hit rays";
  EXPECT_LT(std::abs(r.quality.dV), 5e-4);
  EXPECT_LT(std::abs(r.quality.dA), 1.5e-2);
  EXPECT_LT(r.quality.rms_rel, 5e-3);
  // The quadrature fit beats the naive vertex least squares in volume.
  ASSERT_FALSE(r.comparison.empty());
  EXPECT_LT(std::abs(r.quality.dV), std::abs(r.comparison[0].dV));
}

TEST(Stone, MassAndInertiaOfTheShBodyMatchTheMesh) {
  const Reconstruction& r = stone15();
  EXPECT_LT(std::abs(r.sh_mass.volume / r.mesh_mass.volume - 1), 5e-3);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(r.sh_mass.principal_moments[k] / r.mesh_mass.principal_moments[k] - 1), 5e-3) << k;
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
  for (const char* f : {"block.json", "coefficients.json", "sh_surface.stl", "clump_spheres.csv", "packed_spheres.csv"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / f)) << f;
  EXPECT_NEAR(rep["block"]["volume"].get<double>(), stone15().sh_mass.volume, 1e-12);
  EXPECT_GT(rep["packed"]["spheres"].get<int>(), 100);
}
