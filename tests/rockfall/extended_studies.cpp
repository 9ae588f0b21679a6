// Long rockfall studies (label `extended`): the six field tests of thesis Table 1 and the
// sphere-vs-block comparison of Fig. 11. They check that every run measures its first impact
// and closes the ledger; the coefficients against the field are printed (reported in
// docs/ROCKFALL.md), not asserted beyond A06, which the default suite covers.
#include "scenario/rockfall_scenario.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace {

using namespace rl;

const std::string kSamples = std::string(ROCKLAB_SAMPLES) + "/rockfall/";

nlohmann::json run(const std::string& file) {
  RockfallScenario s = load_rockfall_scenario(kSamples + file);
  return run_rockfall_scenario(s, {});
}

TEST(ExtendedRockfall, SixFieldTests) {
  for (const char* t : {"A06", "A09", "A14", "B13", "B28", "B31"}) {
    const nlohmann::json j = run(std::string("field_tests/") + t + ".toml");
    const auto& c = j["field_comparison"];
    ASSERT_TRUE(c.contains("Rn_E")) << t;
    std::printf("%s: Rn_E %.3f Rt_E %.3f e_n %.3f | field e_n %.2f e_t %.2f\n", t,
                c["Rn_E"].get<double>(), c["Rt_E"].get<double>(), c["e_normal"].get<double>(),
                c["field_e_normal"].get<double>(), c["field_e_tangential"].get<double>());
    EXPECT_LT(j["results"]["rockfall"]["ledger_closure_relative_to_W0"].get<double>(), 1e-3) << t;
  }
}

TEST(ExtendedRockfall, Fig11SphereKeepsItsEnergyTheBlockRotates) {
  const nlohmann::json s = run("studies/fig11_sphere.toml");
  const auto& si = s["results"]["rockfall"]["impacts"][0];
  EXPECT_NEAR(si["Rn_E"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(si["rebound_limit"]["Ek_rotation"].get<double>(), 0.0, 1e-9);
  const nlohmann::json b = run("studies/fig11_clump.toml");
  const auto& bi = b["results"]["rockfall"]["impacts"][0];
  EXPECT_GT(bi["rebound_limit"]["Ek_rotation"].get<double>(),
            0.01 * bi["first_contact"]["Ek"].get<double>());
  EXPECT_LT(bi["Rn_E"].get<double>(), 1.0);
  EXPECT_LT(b["results"]["rockfall"]["ledger_closure_relative_to_W0"].get<double>(), 1e-3);
}

} // namespace
