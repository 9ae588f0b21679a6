// Extended (ctest label `extended`, minutes): the acceptance claims on a 2,000-sphere specimen,
// where the reduced 400-sphere one is small (D/R = 13). Same seed rules, Table 1 parameters,
// 2.5e-7 axial strain per step (halving it moved the 5 MPa peak by 3 % on this specimen).
#include "lab/triaxial.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

using namespace rl;

namespace {

const Specimen& medium_cylinder() {
  static const Specimen s = [] {
    SpecimenSpec spec;
    spec.count = 2000;
    spec.seed = 20180101;
    spec.threads = 1;
    return make_specimen(spec);
  }();
  return s;
}

const nlohmann::json& result(const std::string& model, double sigma3) {
  static std::map<std::pair<std::string, double>, nlohmann::json> cache;
  const auto key = std::make_pair(model, sigma3);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  TriaxialSpec t;
  t.model = model;
  t.sigma3 = sigma3;
  t.threads = 1;
  t.strain_per_step = 2.5e-7;
  BondParams& b = t.bond;
  b.kn = b.ks = 1.516e9;
  b.phi_nt = 0.32e5;
  b.phi_s = 0.9e5;
  b.tan_phi1 = 0.27;
  b.tan_phi2 = 1.7;
  b.phi_ncr = 2.1e5;
  b.tan_phi_r = 0.3;
  const TriaxialOutcome o = run_triaxial(medium_cylinder(), t);
  const auto& r = o.summary["triaxial"];
  std::printf("[ lab      ] 2000 spheres %-12s sigma3 %3.0f MPa: peak q %7.2f MPa, E %5.1f GPa, "
              "tensile share %.3f, %.0f s\n",
              model.c_str(), sigma3 / 1e6, r.value("peak_q", 0.0) / 1e6,
              r.value("young_modulus", 0.0) / 1e9, r["cracks"].value("tensile_share", 0.0),
              o.summary.value("wall_seconds", 0.0));
  return cache[key] = r;
}

} // namespace

TEST(ExtendedTriaxial, MediumSpecimenNewBondVsCbm) {
  const Specimen& s = medium_cylinder();
  std::printf("[ lab      ] 2000-sphere specimen: %zu bonds, porosity %.3f, D %.3f m, H %.3f m\n",
              s.bond_i.size(), s.porosity, s.width(), s.height());
  const double low = result("new_bond", 5e6).value("peak_q", 0.0) /
                     result("contact_bond", 5e6).value("peak_q", 0.0);
  const double high = result("new_bond", 60e6).value("peak_q", 0.0) /
                      result("contact_bond", 60e6).value("peak_q", 0.0);
  EXPECT_NEAR(low, 1.0, 0.05);
  EXPECT_GT(high, 1.05);
  for (const char* m : {"new_bond", "contact_bond"}) {
    EXPECT_LT(result(m, 60e6)["cracks"].value("tensile_share", 1.0),
              result(m, 5e6)["cracks"].value("tensile_share", 0.0))
        << m;
    EXPECT_TRUE(result(m, 60e6).value("cracks_equal_intact_loss", false)) << m;
  }
}
