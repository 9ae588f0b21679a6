// Rockfall lab, engine level: a sphere on a rigid plane against the spring-dashpot solution, the
// energy ledger through impacts, thread-count independence.
#include "lab/rockfall.hpp"
#include "lab/rockfall_probe.hpp"
#include "rockfall_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace rl;

using rockfall_test::sphere_spec;

const nlohmann::json& first_impact(const nlohmann::json& summary) {
  return summary["results"]["rockfall"]["impacts"][0];
}

TEST(RockfallSphere, NoDampingRestitutionIsOne) {
  const auto o = run_rockfall(sphere_spec(0, 0, 0.6));
  const auto& im = first_impact(o.summary);
  ASSERT_TRUE(im["complete"].get<bool>());
  EXPECT_NEAR(im["Rn_E"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(im["e_normal"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(im["Rt_E"].get<double>(), 0.0, 1e-3); // no rotation, no tangential motion
  // Incident speed from the 1.6 m drop.
  EXPECT_NEAR(im["incident_speed"].get<double>(), std::sqrt(2 * 9.81 * 1.6), 1e-3);
}

TEST(RockfallSphere, DampedRestitutionMatchesSpringDashpot) {
  for (double zeta : {0.05, 0.09, 0.2}) {
    const auto o = run_rockfall(sphere_spec(zeta, 0, 0.6));
    const auto& im = first_impact(o.summary);
    ASSERT_TRUE(im["complete"].get<bool>());
    const double e = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(im["e_normal"].get<double>() / e, 1.0, 5e-3) << "zeta " << zeta;
    // Normal impact: the energy coefficient is the velocity ratio.
    EXPECT_NEAR(im["Rn_E"].get<double>() / e, 1.0, 5e-3) << "zeta " << zeta;
  }
}

TEST(RockfallSphere, InclinedBedSplitsNormalAndTangential) {
  auto s = sphere_spec(0, 0, 0.0); // frictionless: tangential velocity kept, normal reversed
  s.incident_angle = 60;
  const auto o = run_rockfall(s);
  const auto& im = first_impact(o.summary);
  ASSERT_TRUE(im["complete"].get<bool>());
  EXPECT_NEAR(im["incident_angle_deg"].get<double>(), 60, 0.05);
  EXPECT_NEAR(im["e_normal"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(im["e_tangential"].get<double>(), 1.0, 1e-3);
  const double ct = std::cos(60 * M_PI / 180), st = std::sin(60 * M_PI / 180);
  EXPECT_NEAR(im["Rn_E"].get<double>(), st, 2e-3); // sqrt(E_kn / E_1)
  EXPECT_NEAR(im["Rt_E"].get<double>(), ct, 2e-3); // sqrt(E_kt / E_1)
}

// A rough two-lobed clump with friction and damping: rotation appears, the ledger closes.
RockfallSpec lobed_spec(int threads) {
  RockfallSpec s = rockfall_test::lobed_block(threads);
  s.incident_angle = 82;
  s.duration = 1.0;
  return s;
}

TEST(RockfallClump, LedgerClosesThroughImpacts) {
  const auto o = run_rockfall(lobed_spec(0));
  const auto& r = o.summary["results"]["rockfall"];
  ASSERT_GE(r["impacts"].size(), 1u);
  EXPECT_LT(r["ledger_closure_relative_to_W0"].get<double>(), 1e-3);
  const auto& im = r["impacts"][0];
  ASSERT_TRUE(im["complete"].get<bool>());
  EXPECT_GT(im["rebound_limit"]["Ek_rotation"].get<double>(), 0.0); // the block spins
  EXPECT_LT(im["Rn_E"].get<double>(), 1.0);
}

TEST(RockfallClump, IdenticalAcrossThreadCounts) {
  const auto a = run_rockfall(lobed_spec(1));
  const auto b = run_rockfall(lobed_spec(2));
  EXPECT_EQ(a.summary["results"]["rockfall"].dump(), b.summary["results"]["rockfall"].dump());
}

} // namespace
