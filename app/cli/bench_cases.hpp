// Named benchmark scenes for `rocklab bench`, built in code so that they need no input files.
#pragma once

#include "core/scene.hpp"

#include <string>
#include <vector>

namespace rl::cli {

struct BenchCase {
  std::string name, description;
  Scene scene;
  std::uint64_t warmup_steps = 0, steps = 0;
};

// granular-dense-20k: 20,000 frictional spheres on a face-centred cubic lattice, radii scattered
// so that about half of the neighbours touch, in a box under gravity: a dense linear-contact
// network at rest.
BenchCase granular_dense(std::size_t n, bool quick);

// bonded-20k: the same pack with every lattice neighbour pair bonded (new bond model, about six
// bonds per sphere), compressed by the top wall.
BenchCase bonded(std::size_t n, bool quick);

std::vector<std::string> bench_case_names();
BenchCase make_bench_case(const std::string& name, bool quick);

} // namespace rl::cli
