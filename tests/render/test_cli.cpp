// `rocklab render` through CLI11, as main() would run it.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>

#include "cli/commands.hpp"
#include "fixture.hpp"
#include "image.hpp"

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

TEST(RenderCli, RendersCrackFramesIntoOut) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 500;
  const Fixture fx = write_fixture("cli", fo);
  const std::string out = fx.dir + "/pics";
  run_cli({"render", fx.dir, "--field", "cracks", "--size", "480x270", "--out", out, "--no-plots",
           "--quiet"});
  for (int i = 0; i < 3; ++i) {
    const std::string f = out + "/cracks_00000" + std::to_string(i) + ".png";
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_EQ(load_png(f).width, 480);
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/cracks.pvd"));
}

TEST(RenderCli, BadInputIsNamed) {
  unsetenv("DISPLAY");
  FixtureOptions fo;
  fo.target_particles = 100;
  const Fixture fx = write_fixture("cli_bad", fo);
  auto message = [](std::vector<std::string> args) -> std::string {
    try {
      run_cli(std::move(args));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(message({"render", fx.dir, "--field", "temperature"}).find("field 'temperature'"),
            std::string::npos);
  EXPECT_NE(message({"render", fx.dir, "--size", "big"}).find("--size 'big'"), std::string::npos);
  EXPECT_NE(message({"render", fx.dir + "/missing"}).find("missing: not a directory"),
            std::string::npos);
  EXPECT_NE(
      message({"render", fx.dir, "--field", "pressure", "--no-plots"}).find("fluid_000000.vtp"),
      std::string::npos);
}
