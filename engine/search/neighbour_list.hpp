// O(N) neighbour search: a cell grid binned once per rebuild, and a Verlet list of all pairs
// whose surfaces are closer than `skin`. The list is valid until some particle has moved more
// than skin/2 since the build. Pairs are sorted by (i, j), i < j, so a rebuild can carry each
// contact's history over by a merge, and the result does not depend on the thread count.
#pragma once

#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace rl {

struct PairCandidates {
  std::vector<std::uint32_t> i, j;  // i < j, sorted by (i, j)
  std::vector<std::uint32_t> first; // first[i] .. first[i+1]: pairs whose smaller index is i
};

// Builds the candidate pairs. `dim` 2 bins in x-y only.
void build_pairs(const std::vector<Vec3>& pos, const std::vector<double>& radius, double skin,
                 int dim, PairCandidates& out);

} // namespace rl
