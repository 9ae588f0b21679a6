// A whole run: frames share one colour range, the video has one frame per snapshot, plots exist.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <memory>
#include <string>

#include "fixture.hpp"
#include "image.hpp"
#include "render/plot/history_plots.hpp"
#include "render/series.hpp"

using namespace rl::render;
using namespace rl::render::test;

namespace {

std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return out;
  std::array<char, 256> buf;
  while (fgets(buf.data(), buf.size(), p.get()))
    out += buf.data();
  return out;
}

} // namespace

TEST(RenderSeries, VideoHasOneFramePerSnapshotAndTheFrameSize) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 1000;
  fo.snapshots = 5;
  const Fixture fx = write_fixture("series", fo);
  SeriesOptions so;
  so.frame.width = 640;
  so.frame.height = 360;
  so.video = true;
  so.video_options.fps = 5;
  const SeriesResult r = render_series(fx.dir, so);
  ASSERT_EQ(r.frames.size(), 5u);
  for (const auto& f : r.frames)
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
  // One range over the series: the last snapshot's maximum.
  EXPECT_DOUBLE_EQ(r.range.first, 0.0);
  EXPECT_NEAR(r.range.second, fo.axial_displacement, 0.06 * fo.axial_displacement);
  ASSERT_TRUE(std::filesystem::exists(r.video));
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=codec_name,width,height,nb_read_frames,r_frame_rate -of csv=p=0 '" +
          r.video + "'");
  EXPECT_EQ(probe, "h264,640,360,5/1,5\n");
  // Plots from history.csv: all four kinds exist for this fixture.
  ASSERT_EQ(r.plots.size(), 4u);
  for (const auto& p : r.plots)
    EXPECT_TRUE(std::filesystem::exists(p)) << p;
  EXPECT_FALSE(r.exported.cracks_pvd.empty());
}

TEST(RenderPlots, StressStrainCurveIsDrawnInTheFirstSeriesColour) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 50;
  const Fixture fx = write_fixture("plots", fo);
  const auto files = history_plots(fx.dir + "/history.csv", fx.dir + "/plots", 800, 500);
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(std::filesystem::path(files[0]).filename(), "stress_strain.png");
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(std::filesystem::path(files[3]).filename(), "energy.png");
  const Image img = load_png(files[0]);
  EXPECT_EQ(img.width, 800);
  const Rgb c = plot_colour(0);
  const int line = img.count(0, 0, img.width, img.height, [&](int r, int g, int b) {
    return std::abs(r - c[0]) < 30 && std::abs(g - c[1]) < 30 && std::abs(b - c[2]) < 30;
  });
  EXPECT_GT(line, 400); // a 2.5 px curve across most of the plot
}
