// The thesis's trends on the reduced injection specimen (spec §5.10, issue 13 acceptance): the
// breakdown pressure rises with sigma_3 (Sect. 3.4), with viscosity (Sect. 4.2) and with rate
// (Sect. 4.3); at 20:10 the main fracture runs within 20 degrees of sigma_1 (x); most cracks are
// tensile. One injection per point on the 100 x 100 mm specimen: minutes each, so this file is
// the `extended` label (ctest -L extended); docs/HYDROFRAC.md has the measured table.
#include "disc_fixtures.hpp"

#include "lab/injection.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace rl;

// The trends of Sects. 3.4-4.3 on the reduced specimen (one run per point).
TEST(Injection, BreakdownRisesWithConfinementViscosityAndRate) {
  const Specimen& s = disc_test::bored_specimen();
  auto pb = [&](double s3, double mu, double q, InjectionOutcome* keep = nullptr) {
    InjectionSpec spec = disc_test::base_injection(20e6, s3);
    spec.fluid.viscosity = mu;
    spec.fluid.injection_rate = q;
    InjectionOutcome o = run_injection(s, spec);
    const auto& j = o.summary["injection"];
    std::printf("20:%g MPa, mu %g, Q %g: p_b %.4g MPa (III.13 %.4g), t_b %.4g s, stop %s, "
                "tensile %d shear %d, axis %.1f deg, wings %d, %.1f s\n",
                s3 / 1e6, mu, q, j["breakdown_pressure"].get<double>() / 1e6,
                j["kirsch"]["breakdown_pressure"].get<double>() / 1e6,
                j["breakdown_time"].get<double>(), j["stop_reason"].get<std::string>().c_str(),
                j["cracks"]["tensile"].get<int>(), j["cracks"]["shear"].get<int>(),
                j["fracture"]["segment_axis_from_sigma1_deg"].get<double>(),
                j["fracture"]["wings"].get<int>(), o.summary["wall_seconds"].get<double>());
    const double v = j["breakdown_pressure"].get<double>();
    if (keep) *keep = std::move(o);
    return v;
  };
  InjectionOutcome at_20_10;
  const double base = pb(20e6, 1e-3, 1e-5);
  const double s15 = pb(15e6, 1e-3, 1e-5);
  const double s10 = pb(10e6, 1e-3, 1e-5, &at_20_10);
  EXPECT_GT(base, s15);
  EXPECT_GT(s15, s10);
  EXPECT_GT(base, pb(20e6, 1e-4, 1e-5)); // viscosity
  EXPECT_LT(base, pb(20e6, 3e-3, 1e-5));
  EXPECT_GT(base, pb(20e6, 1e-3, 2e-6)); // rate
  EXPECT_LT(base, pb(20e6, 1e-3, 5e-5));
  const auto& j = at_20_10.summary["injection"];
  EXPECT_LT(j["fracture"]["segment_axis_from_sigma1_deg"].get<double>(), 20.0);
  EXPECT_GT(j["cracks"]["tensile_share"].get<double>(), 0.5);
}
