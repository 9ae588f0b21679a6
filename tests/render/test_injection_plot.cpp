// The bore-pressure curve of an injection run with its stages (render/plot/injection_plot): drawn
// from a run directory's history.csv and summary.json "injection" (as engine/lab/injection
// writes them); a directory without the stages is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fixture.hpp"
#include "image.hpp"
#include "render/plot/injection_plot.hpp"

using namespace rl::render::test;

TEST(InjectionPlot, BorePressureCurveWithItsStages) {
  unsetenv("DISPLAY");
  const std::string dir = scratch_dir("injection_plot_run");
  {
    std::ofstream h(dir + "/history.csv");
    h << "step,time,injection_pressure\n";
    for (int k = 0; k <= 200; ++k) { // a rise to 40 MPa at 1 s, a drop, a plateau
      const double t = 0.01 * k;
      const double p = t < 1 ? 40e6 * t : 40e6 * (0.6 + 0.4 * std::exp(-10 * (t - 1)));
      h << k << ',' << t << ',' << p << '\n';
    }
  }
  std::ofstream(dir + "/summary.json") << R"({"injection": {"start_time": 0,
    "kirsch": {"breakdown_pressure": 59.9e6},
    "stages": {"alpha1": {"seen": true, "time": 0.8, "pressure": 32e6},
               "breakdown": {"time": 1.0, "pressure": 40e6},
               "drop": {"seen": true, "time": 1.03, "pressure": 35e6},
               "end": {"time": 2.0, "pressure": 24e6}}}})";
  const std::string png = dir + "/render/bore_pressure_stages.png";
  rl::render::injection_pressure_plot(dir, png, 640, 360);
  ASSERT_TRUE(std::filesystem::exists(png));
  const Image im = load_png(png);
  const int coloured =
      im.count(0, 0, im.width, im.height, [](int r, int g, int b) { return !is_white(r, g, b); });
  EXPECT_GT(coloured, 2000); // axes, the curve, the marks, the legend
  std::filesystem::remove(dir + "/summary.json");
  std::ofstream(dir + "/summary.json") << R"({"status": "completed"})";
  EXPECT_THROW(rl::render::injection_pressure_plot(dir, png, 640, 360), std::runtime_error);
}
