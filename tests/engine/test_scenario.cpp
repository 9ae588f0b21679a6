// Bad scenario input stops before any work, naming the file, the line and what was expected.
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

using namespace rl;

namespace {
const char* kGood = R"(
[simulation]
duration = 0.01
[[material]]
name = "rock"
density = 2650
kn = 1e6
[[particle]]
position = [0, 0, 0]
radius = 0.01
material = "rock"
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "case.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find(where), std::string::npos) << "message: " << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg;
}
} // namespace

TEST(Scenario, AGoodFileLoads) {
  Scenario s = parse_scenario(kGood, "good.toml");
  EXPECT_EQ(s.scene.particles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.run.duration, 0.01);
  EXPECT_EQ(s.scene.materials[0].name, "rock");
}

TEST(Scenario, UnknownKeyNamesFileLineAndTheKnownKeys) {
  std::string t = kGood;
  t += "radus = 3\n";
  // the stray key lands in the last table, [[particle]], on line 12
  expect_error(t, "case.toml:12", "unknown key 'radus'");
  expect_error(t, "", "expected one of:");
}

TEST(Scenario, WrongTypeIsReported) {
  std::string t = kGood;
  t.replace(t.find("radius = 0.01"), 13, "radius = \"big\"");
  expect_error(t, "case.toml:10", "'radius' in [[particle]] #1 must be a number");
}

TEST(Scenario, NegativeRadiusIsRefused) {
  std::string t = kGood;
  t.replace(t.find("radius = 0.01"), 13, "radius = -0.01");
  expect_error(t, "case.toml:10", "must be > 0");
}

TEST(Scenario, MissingRequiredKey) {
  std::string t = kGood;
  t.replace(t.find("duration = 0.01"), 15, "");
  expect_error(t, "case.toml", "[simulation] needs 'duration'");
}

TEST(Scenario, UnknownMaterialAndWall) {
  std::string t = kGood;
  t.replace(t.find("material = \"rock\""), 17, "material = \"granite\"");
  expect_error(t, "case.toml", "unknown material 'granite'");
  std::string u =
      std::string(kGood) + "[[probe]]\ntype = \"rolling\"\nparticle = 0\nwall = \"floor\"\n";
  expect_error(u, "case.toml", "unknown wall 'floor'");
}

TEST(Scenario, SyntaxErrorHasALine) {
  expect_error("[simulation\nduration = 1\n", "case.toml:1", "TOML syntax error");
}

TEST(Scenario, MissingFileIsNamed) {
  try {
    load_scenario("/nonexistent/x.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.toml"), std::string::npos);
  }
}

TEST(Scenario, BadChoiceListsTheOptions) {
  std::string t = std::string(kGood) + "[[wall]]\ntype = \"sphere\"\nkn = 1e6\n";
  expect_error(t, "case.toml", "must be one of: plane, rectangle, cylinder, box");
}

TEST(Scenario, DeactivationTableIsReadAndChecked) {
  const std::string good = std::string(kGood) +
                           "[deactivation]\nsleep_speed = 0.002\nsleep_time = 0.1\n"
                           "domain_min = [-1, -1, -1]\ndomain_max = [1, 1, 2]\n";
  Scenario s = parse_scenario(good, "good.toml");
  EXPECT_EQ(s.scene.options.sleep_speed, 0.002);
  EXPECT_EQ(s.scene.options.sleep_time, 0.1);
  EXPECT_TRUE(s.scene.options.has_domain());
  EXPECT_EQ(s.scene.options.domain_max.z, 2.0);
  // An inverted box names the line of domain_max; half a box is refused; unknown keys listed.
  expect_error(std::string(kGood) +
                   "[deactivation]\ndomain_min = [0, 0, 0]\ndomain_max = [1, -1, 1]\n",
               "case.toml:14", "'domain_max' must exceed 'domain_min'");
  expect_error(std::string(kGood) + "[deactivation]\ndomain_min = [0, 0, 0]\n", "case.toml",
               "needs both domain_min and domain_max");
  expect_error(std::string(kGood) + "[deactivation]\nsleep_sped = 1\n", "case.toml:13",
               "unknown key 'sleep_sped'");
  expect_error(std::string(kGood) + "[deactivation]\nsleep_speed = -1\n", "case.toml:13",
               "sleep_speed");
}
