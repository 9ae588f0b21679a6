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

// granular-dense-20k: ~20,000 frictional spheres (19,683: complete layers) in a confined,
// compressed simple-cubic pack (every lattice neighbour touching: coordination 6), linear
// contacts, six box walls, gravity: a dense contact network at rest.
BenchCase granular_dense(std::size_t n, bool quick);

// bonded-20k: the same pack with every lattice neighbour pair bonded (new bond model, about six
// bonds per sphere), compressed by the top wall.
BenchCase bonded(std::size_t n, bool quick);

// granular-asleep-20k: granular-dense-20k with sleeping on; after the warm-up the whole pack is
// asleep (what a resting body costs).
BenchCase granular_asleep(std::size_t n, bool quick);

// granular-flow-20k: a loose random polydisperse column falling onto the floor of the box
// (compaction and collisions; neighbour lists rebuilt every few tens of steps).
BenchCase granular_flow(std::size_t n, bool quick);

// granular-dense-{5,20,80,320}k, bonded-{5,20,80,320}k, granular-asleep-20k, granular-flow-20k
// and granular-dense-20k-ledger, bonded-20k-ledger (energy ledger on).
std::vector<std::string> bench_case_names();
// What `rocklab bench` runs without --case: every case; with --quick, the small ones (5k-80k
// granular, bonded-20k), short.
std::vector<std::string> default_bench_cases(bool quick);
BenchCase make_bench_case(const std::string& name, bool quick);

} // namespace rl::cli
