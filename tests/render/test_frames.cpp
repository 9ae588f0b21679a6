// Rendered frames of known scenes have the colours they must have, where they must have them.
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "image.hpp"
#include "render/frame_renderer.hpp"
#include "render/scene/colour.hpp"

using namespace rl::render;
using namespace rl::render::test;

namespace {

constexpr int kW = 800, kH = 450;
// The views occupy at least x < 0.78 W below the title strip (top 8 %); the side panel holds the
// legend, whose text uses the category colours, so colour counts stay inside the views.
constexpr int kViewX1 = static_cast<int>(0.78 * kW) - 2;
// Fields with a colour bar have a narrower panel: their view spans x < 0.86 W.
constexpr int kBarViewCentre = static_cast<int>(0.86 * kW) / 2;
constexpr int kViewY0 = static_cast<int>(0.08 * kH) + 2;

FrameOptions options(Field f) {
  FrameOptions o;
  o.field = f;
  o.width = kW;
  o.height = kH;
  return o;
}

class Frames : public ::testing::Test {
protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

} // namespace

TEST_F(Frames, DisplacementTopIsHighEndBottomIsLowEnd) {
  FixtureOptions fo;
  fo.target_particles = 3000;
  const Fixture fx = write_fixture("disp", fo);
  FrameOptions o = options(Field::Displacement);
  o.section = false;
  o.walls = false;
  o.camera = CameraPreset::Front;
  FrameRenderer fr(o);
  const std::string png = fx.dir + "/render/d.png";
  const FrameInfo info = fr.render_snapshot(fx.vtu.back(), png);
  EXPECT_EQ(info.particles, fx.particles);
  EXPECT_GT(info.spheres_drawn, 0u);
  EXPECT_LT(info.spheres_drawn, fx.particles); // occlusion culling dropped hidden spheres
  EXPECT_DOUBLE_EQ(info.range.first, 0.0);
  EXPECT_NEAR(info.range.second, fo.axial_displacement, 1e-12 + 0.06 * fo.axial_displacement);
  const Image img = load_png(png);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  // Find the specimen's vertical extent along the view's centre column.
  const int cx = kBarViewCentre;
  int top = -1, bottom = -1;
  for (int y = kViewY0; y < kH; ++y) {
    const auto c = img.at(cx, y);
    if (!is_white(c[0], c[1], c[2])) {
      if (top < 0) top = y;
      bottom = y;
    }
  }
  ASSERT_GT(top, 0);
  ASSERT_GT(bottom - top, kH / 2); // the specimen fills most of the height
  const int band = (bottom - top) / 12;
  // Top band (largest |u|): red end of the map; bottom band (|u| ~ 0): blue end.
  const int red_top = img.count(cx - 40, top, cx + 40, top + band, is_reddish);
  const int blue_top = img.count(cx - 40, top, cx + 40, top + band, is_blueish);
  const int red_bottom = img.count(cx - 40, bottom - band, cx + 40, bottom, is_reddish);
  const int blue_bottom = img.count(cx - 40, bottom - band, cx + 40, bottom, is_blueish);
  EXPECT_GT(red_top, 10 * std::max(1, blue_top));
  EXPECT_GT(blue_bottom, 10 * std::max(1, red_bottom));
}

TEST_F(Frames, DisplacementWithSectionHasTwoViews) {
  FixtureOptions fo;
  fo.target_particles = 2000;
  const Fixture fx = write_fixture("disp_section", fo);
  FrameRenderer fr(options(Field::Displacement));
  const std::string png = fx.dir + "/render/ds.png";
  fr.render_snapshot(fx.vtu.back(), png);
  const Image img = load_png(png);
  // Both halves of the view area hold specimen pixels; between them is white.
  const int half = kBarViewCentre;
  auto coloured = [](int r, int g, int b) { return !is_white(r, g, b); };
  EXPECT_GT(img.count(0, kViewY0, half, kH, coloured), 5000);
  EXPECT_GT(img.count(half, kViewY0, 2 * kBarViewCentre, kH, coloured), 5000);
}

TEST_F(Frames, TensileOnlyCrackMapHasNoShearColour) {
  FixtureOptions fo;
  fo.target_particles = 1500;
  fo.tensile_only = true;
  const Fixture fx = write_fixture("cracks_tensile", fo);
  FrameOptions o = options(Field::Cracks);
  FrameRenderer fr(o);
  const std::string png = fx.dir + "/render/c.png";
  fr.render_snapshot(fx.vtu.back(), png);
  const Image img = load_png(png);
  EXPECT_GT(img.count(0, kViewY0, kViewX1, kH, is_reddish), 300);
  EXPECT_EQ(img.count(0, kViewY0, kViewX1, kH, is_blueish), 0);
  EXPECT_EQ(img.count(0, kViewY0, kViewX1, kH, is_tealish), 0);
}

TEST_F(Frames, ShearOnlyCrackMapHasNoTensileColour) {
  FixtureOptions fo;
  fo.target_particles = 1500;
  fo.shear_only = true;
  const Fixture fx = write_fixture("cracks_shear", fo);
  FrameRenderer fr(options(Field::Cracks));
  const std::string png = fx.dir + "/render/c.png";
  fr.render_snapshot(fx.vtu.back(), png);
  const Image img = load_png(png);
  EXPECT_GT(img.count(0, kViewY0, kViewX1, kH, is_blueish), 300);
  EXPECT_EQ(img.count(0, kViewY0, kViewX1, kH, is_reddish), 0);
  EXPECT_EQ(img.count(0, kViewY0, kViewX1, kH, is_orangeish), 0);
}

TEST_F(Frames, CracksAppearOverTime) {
  FixtureOptions fo;
  fo.target_particles = 1500;
  fo.tensile_only = true;
  const Fixture fx = write_fixture("cracks_time", fo);
  FrameRenderer fr(options(Field::Cracks));
  // The first snapshot is at t = 0: only the crack broken at t = 0 exists.
  fr.render_snapshot(fx.vtu.front(), fx.dir + "/render/c0.png");
  fr.render_snapshot(fx.vtu.back(), fx.dir + "/render/c1.png");
  const int early = load_png(fx.dir + "/render/c0.png").count(0, kViewY0, kViewX1, kH, is_reddish);
  const int late = load_png(fx.dir + "/render/c1.png").count(0, kViewY0, kViewX1, kH, is_reddish);
  EXPECT_GT(late, 10 * std::max(1, early));
}

TEST_F(Frames, CompressionOnlyForceChainsHaveNoTensionColour) {
  FixtureOptions fo;
  fo.target_particles = 800;
  fo.two_d = true;
  const Fixture fx = write_fixture("forces_c", fo);
  FrameRenderer fr(options(Field::Forces));
  const std::string png = fx.dir + "/render/f.png";
  fr.render_snapshot(fx.vtu.back(), png);
  const Image img = load_png(png);
  EXPECT_GT(img.count(0, kViewY0, kViewX1, kH, is_blueish), 500);
  EXPECT_EQ(img.count(0, kViewY0, kViewX1, kH, is_reddish), 0);
}

TEST_F(Frames, TensionChainsUseTheTensionColour) {
  FixtureOptions fo;
  fo.target_particles = 800;
  fo.two_d = true;
  fo.tension_contacts = true;
  const Fixture fx = write_fixture("forces_t", fo);
  FrameRenderer fr(options(Field::Forces));
  const std::string png = fx.dir + "/render/f.png";
  fr.render_snapshot(fx.vtu.back(), png);
  const Image img = load_png(png);
  EXPECT_GT(img.count(0, kViewY0, kViewX1, kH, is_blueish), 300);
  EXPECT_GT(img.count(0, kViewY0, kViewX1, kH, is_reddish), 300);
}

TEST_F(Frames, PressureHighAtTheBoreholeLowAtTheEdge) {
  FixtureOptions fo;
  fo.target_particles = 900;
  fo.two_d = true;
  fo.fluid = true;
  fo.cracks = false;
  const Fixture fx = write_fixture("pressure", fo);
  FrameOptions o = options(Field::Pressure);
  FrameRenderer fr(o);
  const std::string png = fx.dir + "/render/p.png";
  const FrameInfo info = fr.render_snapshot(fx.vtu.back(), png);
  EXPECT_GT(info.range.second, 1e7);
  const Image img = load_png(png);
  const int cx = kBarViewCentre, cy = kViewY0 + (kH - kViewY0) / 2;
  // Around the borehole (off its black outline): red; near the plate's corner: blue.
  EXPECT_GT(img.count(cx + 20, cy - 5, cx + 30, cy + 5, is_reddish), 50);
  const int plate = static_cast<int>(0.45 * (kH - kViewY0)); // half the plate, in pixels (approx.)
  EXPECT_GT(img.count(cx - plate + 2, cy - plate + 2, cx - plate + 12, cy - plate + 12, is_blueish),
            50);
}

TEST_F(Frames, MissingArrayIsNamed) {
  FixtureOptions fo;
  fo.target_particles = 200;
  fo.contacts = false;
  const Fixture fx = write_fixture("missing_contacts", fo);
  FrameRenderer fr(options(Field::Forces));
  try {
    fr.render_snapshot(fx.vtu.back(), fx.dir + "/render/f.png");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("contacts_000002.vtp"), std::string::npos) << e.what();
  }
}

TEST_F(Frames, OcclusionCullingChangesNoPixel) {
  FixtureOptions fo;
  fo.target_particles = 4000;
  const Fixture fx = write_fixture("cull", fo);
  FrameOptions o = options(Field::Displacement);
  o.walls = false;
  o.range = std::make_pair(0.0, fo.axial_displacement);
  FrameRenderer culled(o);
  o.cull = false;
  FrameRenderer full(o);
  const FrameInfo a = culled.render_snapshot(fx.vtu.back(), fx.dir + "/render/culled.png");
  const FrameInfo b = full.render_snapshot(fx.vtu.back(), fx.dir + "/render/full.png");
  // A small specimen (radius ~7 particles) has a large visible share; still ~half are hidden.
  EXPECT_LT(a.spheres_drawn, b.spheres_drawn * 6 / 10) << a.particles << " particles";
  const Image ia = load_png(fx.dir + "/render/culled.png");
  const Image ib = load_png(fx.dir + "/render/full.png");
  ASSERT_EQ(ia.data.size(), ib.data.size());
  int differ = 0;
  for (int y = 0; y < ia.height; ++y)
    for (int x = 0; x < ia.width; ++x) {
      const auto p = ia.at(x, y), q = ib.at(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24) ++differ;
    }
  EXPECT_EQ(differ, 0);
}

TEST_F(Frames, ReferenceStateGivesTheStrainIntervalDisplacement) {
  FixtureOptions fo;
  fo.target_particles = 500;
  const Fixture fx = write_fixture("reference", fo); // u grows linearly: 0, A/2, A
  FrameOptions o = options(Field::Displacement);
  o.reference_vtu = fx.vtu[1];
  FrameRenderer fr(o);
  const FrameInfo info = fr.render_snapshot(fx.vtu[2], fx.dir + "/render/r.png");
  // u(t2) - u(t1) is half of u(t2): the top particles moved A/2 in the interval.
  EXPECT_NEAR(info.range.second, 0.5 * fo.axial_displacement, 0.06 * fo.axial_displacement);
}
