#include "geometry/io/block_io.hpp"
#include "shapes.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace rl::geom;
using namespace rl::geom::test;

TEST(CoefficientsFile, RoundTripAndClearErrors) {
  ShModel s = constant_radius(0.04, 3);
  s.a(sh_index(2, -1), 0) = 0.0031;
  s.a(sh_index(3, 3), 0) = -0.0007;
  const std::string p = temp_path("coefficients.json");
  write_coefficients(s, p);
  const ShModel r = read_coefficients(p);
  EXPECT_EQ(r.degree, 3);
  EXPECT_EQ(r.kind, ShKind::Radial);
  EXPECT_EQ((r.a - s.a).cwiseAbs().maxCoeff(), 0.0);
  const std::string bad = temp_path("bad.json");
  std::ofstream(bad) << "{\"degree\": 2}";
  try {
    read_coefficients(bad);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
  }
  EXPECT_THROW(read_coefficients(temp_path("nope.json")), GeometryError);
}
