// The render layer drawing the engine's own fluid snapshots (until this test it had only drawn
// the synthetic fixture): a rigid lattice with a bore, injected through rl::run, then
// `rocklab render <dir> --field pressure`. The bore's surroundings are the hot end of the colour
// map, the far corners the cold end.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

#include "cli/commands.hpp"
#include "fixture.hpp"
#include "fluid_scenes.hpp"
#include "image.hpp"
#include "lab/run.hpp"

using namespace rl;
using namespace rl::render::test;

namespace {

void run_cli(std::vector<std::string> args) {
  CLI::App app{"rocklab"};
  app.require_subcommand(1);
  rl::cli::register_render(app);
  std::vector<const char*> argv{"rocklab"};
  for (auto& a : args)
    argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
}

} // namespace

TEST(FluidRender, EngineSnapshotsDrawAsPressureField) {
  unsetenv("DISPLAY");
  const std::string dir = scratch_dir("fluid_engine_run");
  const double s = 2e-3;
  const int n = 31, c = n / 2; // bore: the 5 x 5 sites around the centre removed
  Simulation sim = fluid_test::lattice(
      n, n, s, 2e-3, [&](int i, int j) { return std::abs(i - c) <= 2 && std::abs(j - c) <= 2; });
  FluidSpec f;
  f.aperture.e_ini = 2e-6; // diffusion reaches ~6 spacings over the run
  f.aperture.e_res = 1e-6;
  f.bore = Bore{{c * s, c * s, 0}, 2.5 * s};
  f.injection_rate = 2e-7;
  f.impermeable = impermeable_band(sim.particles(), 1.2 * s);
  sim.start_fluid(f);
  std::vector<std::unique_ptr<Probe>> probes;
  RunOptions o;
  o.max_steps = 100;
  o.snapshot_interval = 0.1;
  o.history_interval = 0.01;
  o.out_dir = dir;
  const RunOutcome out = run(sim, probes, o);
  ASSERT_EQ(out.status, "completed");
  std::ofstream(dir + "/summary.json") << summary(sim, probes, out).dump(2);
  ASSERT_TRUE(std::filesystem::exists(dir + "/snapshots/fluid_000002.vtp"));
  const FluidNetwork& net = *sim.fluid();
  ASSERT_GT(net.bore_pressure(), 0);

  run_cli({"render", dir, "--field", "pressure", "--size", "800x450", "--quiet"});
  const std::string png = dir + "/render/pressure_000002.png";
  ASSERT_TRUE(std::filesystem::exists(png)) << png;
  const Image img = load_png(png);
  ASSERT_EQ(img.width, 800);
  // The plot of the history's injection_pressure column.
  EXPECT_TRUE(std::filesystem::exists(dir + "/render/pressure.png"));
  // The specimen is centred in the view left of the colour bar: red around the bore (just off
  // its outline), blue near the impermeable band's inner edge (low pressure far from the bore).
  const int cx = static_cast<int>(0.86 * 800) / 2,
            cy = static_cast<int>(0.08 * 450) + 2 + (450 - (static_cast<int>(0.08 * 450) + 2)) / 2;
  EXPECT_GT(img.count(cx + 22, cy - 4, cx + 32, cy + 4, is_reddish), 30);
  EXPECT_GT(img.count(cx - 150, cy - 150, cx - 120, cy - 120, is_blueish), 100);
}
