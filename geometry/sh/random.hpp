// Random reconstruction (thesis ch. IV §3.2, Fig. 8): new blocks whose SH descriptors L_n
// equal the reference's, degree by degree, with random "phases" (directions of the
// coefficient vector within each degree).
#pragma once

#include "geometry/sh/model.hpp"

#include <cstdint>

namespace rl::geom {

struct RandomBlockOptions {
  int keep_up_to_degree = 0;         // degrees <= this are copied (0: keep the size a_00)
  int max_tries = 100;               // redraws when a draw is not a valid star-shaped surface
  double min_radius_fraction = 0.05; // r > this x mean radius everywhere
};

// Deterministic for a given (reference, seed). Radial models only.
ShModel random_block(const ShModel& reference, std::uint64_t seed,
                     const RandomBlockOptions& opt = {});

// Smallest r on a fine grid (validity check for radial models).
double min_radius(const ShModel& s, int n_theta = 0);

} // namespace rl::geom
