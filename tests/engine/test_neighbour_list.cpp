// The cell-list/Verlet search finds exactly the pairs a brute-force search finds.
#include "search/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace rl;

namespace {
void check_against_brute_force(int dim, std::size_t n, double spread) {
  std::mt19937_64 rng(11 + dim);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Vec3> pos(n);
  std::vector<double> rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = {U(rng) * spread, U(rng) * spread, dim == 3 ? U(rng) * spread : 0.0};
    rad[i] = 0.01 + 0.03 * U(rng); // polydisperse, ratio 4
  }
  const double skin = 0.005;
  PairCandidates c;
  build_pairs(pos, rad, skin, dim, c);
  std::set<std::pair<std::uint32_t, std::uint32_t>> got, want;
  for (std::size_t p = 0; p < c.i.size(); ++p) {
    ASSERT_LT(c.i[p], c.j[p]);
    if (p > 0) {
      ASSERT_TRUE(c.i[p - 1] < c.i[p] || (c.i[p - 1] == c.i[p] && c.j[p - 1] < c.j[p]));
    }
    got.insert({c.i[p], c.j[p]});
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = rad[i] + rad[j] + skin;
      if (norm2(pos[j] - pos[i]) < reach * reach) want.insert({std::uint32_t(i), std::uint32_t(j)});
    }
  EXPECT_EQ(got, want);
  EXPECT_EQ(c.first.size(), n + 1);
}
} // namespace

TEST(NeighbourList, MatchesBruteForce3D) {
  check_against_brute_force(3, 3000, 1.0);
}
TEST(NeighbourList, MatchesBruteForce2D) {
  check_against_brute_force(2, 3000, 2.0);
}
TEST(NeighbourList, HandlesAFewFarAwayParticles) {
  std::vector<Vec3> pos{{0, 0, 0}, {0.015, 0, 0}, {1e3, 0, 0}, {1e3 + 0.01, 0, 0}};
  std::vector<double> rad(4, 0.01);
  PairCandidates c;
  build_pairs(pos, rad, 0.001, 3, c);
  ASSERT_EQ(c.i.size(), 2u);
  EXPECT_EQ(c.j[0], 1u);
  EXPECT_EQ(c.j[1], 3u);
}
