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
