// Frame time of the displacement picture at 1280x720 for 20k and 100k spheres, software GL
// (label extended). Each frame is the whole render_snapshot call: read the VTU, colour, cull,
// draw, read back, write the PNG. Prints frames per second; asserts the 20k budget (0.3 s).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <gtest/gtest.h>
#include <thread>

#include "fixture.hpp"
#include "render/frame_renderer.hpp"

using namespace rl::render;
using namespace rl::render::test;

namespace {

struct Timing {
  double mean = 0, best = 1e9;
  double cpu = 0; // process CPU seconds per frame, all threads (llvmpipe's too): load-independent
  std::size_t drawn = 0, particles = 0;
};

Timing time_frames(const Fixture& fx, bool section, int frames) {
  FrameOptions o;
  o.width = 1280;
  o.height = 720;
  o.section = section;
  o.range = std::make_pair(0.0, 2e-4);
  FrameRenderer fr(o);
  fr.render_snapshot(fx.vtu.back(), fx.dir + "/render/warmup.png"); // context + shader compile
  Timing t;
  double total = 0;
  const std::clock_t c0 = std::clock();
  for (int i = 0; i < frames; ++i) {
    const FrameInfo info = fr.render_snapshot(fx.vtu[static_cast<std::size_t>(i) % fx.vtu.size()],
                                              fx.dir + "/render/f" + std::to_string(i) + ".png");
    total += info.seconds;
    t.best = std::min(t.best, info.seconds);
    t.drawn = info.spheres_drawn;
    t.particles = info.particles;
  }
  t.mean = total / frames;
  t.cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / frames;
  return t;
}

void report(const char* what, const Timing& t) {
  double load = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1;
    std::fclose(f);
  }
  std::printf("[bench_render] %-32s %6zu spheres (%5zu drawn): %.3f s/frame mean, %.3f best, "
              "%.1f fps; CPU %.3f s/frame (%u hw threads, load %.1f)\n",
              what, t.particles, t.drawn, t.mean, t.best, 1.0 / t.mean, t.cpu,
              std::thread::hardware_concurrency(), load);
  ::testing::Test::RecordProperty(std::string(what) + "_seconds_per_frame", std::to_string(t.mean));
}

} // namespace

TEST(RenderBenchExtended, Spheres20kAt720p) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 20000;
  fo.snapshots = 3;
  fo.contacts = false;
  const Fixture fx = write_fixture("bench20k", fo);
  const Timing one = time_frames(fx, false, 6);
  report("20k, whole specimen", one);
  const Timing two = time_frames(fx, true, 6);
  report("20k, whole specimen + section", two);
  EXPECT_LE(one.mean, 0.3);
  EXPECT_LE(two.mean, 0.3);
}

TEST(RenderBenchExtended, Spheres100kAt720p) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 100000;
  fo.snapshots = 2;
  fo.contacts = false;
  const Fixture fx = write_fixture("bench100k", fo);
  report("100k, whole specimen", time_frames(fx, false, 4));
  report("100k, whole specimen + section", time_frames(fx, true, 4));
}

// Example figures for docs/img (not a check): ROCKLAB_DOCS_IMG=<dir> bench_render
//   --gtest_filter=*DocsExamples*
TEST(RenderBenchExtended, DocsExamples) {
  const char* dir = std::getenv("ROCKLAB_DOCS_IMG");
  if (!dir || !*dir) GTEST_SKIP() << "set ROCKLAB_DOCS_IMG to write the example figures";
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 20000;
  fo.snapshots = 2;
  fo.contacts = false;
  fo.shear_band = true;
  const Fixture fx = write_fixture("docs", fo);
  FrameOptions o;
  o.width = 960;
  o.height = 540;
  o.title = "synthetic shear band (fixture)";
  FrameRenderer disp(o);
  disp.render_snapshot(fx.vtu.back(), std::string(dir) + "/displacement.png");
  o.field = Field::Cracks;
  o.title = "synthetic crack band (fixture)";
  FrameRenderer cracks(o);
  cracks.render_snapshot(fx.vtu.back(), std::string(dir) + "/cracks.png");
}
