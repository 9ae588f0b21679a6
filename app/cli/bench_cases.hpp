// Named benchmark scenes for `rocklab bench`, built in code so that they need no input files.
#pragma once

#include "core/scene.hpp"

#include <functional>
#include <string>
#include <vector>

namespace rl {
class Simulation;
}

namespace rl::cli {

struct BenchCase {
  std::string name, description;
  Scene scene;
  std::uint64_t warmup_steps = 0, steps = 0;
  // Optional: called on the simulation before the warm-up (e.g. wall servos) and after it (e.g.
  // the fluid network starts); neither is timed.
  std::function<void(Simulation&)> prepare, after_warmup;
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

// fluid-2d-off / fluid-2d-on: one 2D bonded disc specimen (about 10,000 discs) with a 15 mm bore,
// four walls servoing 20 MPa, the ch. III bond; `on` starts the fluid network after the warm-up
// and injects into the bore (Table III.2 fluid, Q = 1e-5 m^3/s): the difference is the fluid's
// cost per step (issue 13, goal: at most +50 %).
BenchCase fluid_2d(bool fluid, bool quick);

// granular-flow-20k: a loose random polydisperse column falling onto the floor of the box
// (compaction and collisions; neighbour lists rebuilt every few tens of steps).
BenchCase granular_flow(std::size_t n, bool quick);

// jointed-20k: a Table II.2-like cuboid specimen (20,000 spheres, r 0.8-1.2 mm) in the triaxial
// lab's walls, bedded at theta = 45 deg (ch. II: smooth joints and 91 orientation groups), the top
// platen compressing; bonded-specimen-20k: the same specimen without the bedding (the joints'
// and groups' own cost is the difference).
BenchCase bedded_specimen(std::size_t n, bool quick, bool joints);

// granular-dense-{5,20,80,320}k, bonded-{5,20,80,320}k, granular-asleep-20k, granular-flow-20k,
// granular-dense-20k-ledger, bonded-20k-ledger (energy ledger on), fluid-2d-{off,on},
// bonded-specimen-20k and jointed-20k.
std::vector<std::string> bench_case_names();
// What `rocklab bench` runs without --case: every case; with --quick, the small ones (5k-80k
// granular, bonded-20k), short.
std::vector<std::string> default_bench_cases(bool quick);
BenchCase make_bench_case(const std::string& name, bool quick);

} // namespace rl::cli
