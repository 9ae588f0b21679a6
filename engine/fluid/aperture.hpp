// The hydraulic aperture of a pipe (Eq. III.11 and the spec's reading in tension; ApertureLaw in
// fluid_spec.hpp). Used by the stage for every pipe at every step, and by tests and labs.
#pragma once

#include "fluid/fluid_spec.hpp"

#include <algorithm>
#include <cmath>

namespace rl {

// alpha per newton of normal force for a pair with radii summing to rsum: the stress reading
// sigma_n = F_n / (rsum x 1 m) in MPa (alpha in 1/MPa), or the force itself (alpha in 1/N).
inline double aperture_alpha_per_newton(const ApertureLaw& law, double rsum) {
  return law.reading == NormalReading::Stress ? law.alpha * 1e-6 / rsum : law.alpha;
}

// The aperture cap of a pair, m: e_max, or the pair's mean radius.
inline double aperture_cap(const ApertureLaw& law, double rsum) {
  return law.e_max > 0 ? law.e_max : 0.5 * rsum;
}

// fn: normal force, compression positive, N; opening: separation beyond force-free, m (used only
// when fn <= 0); alpha_n = aperture_alpha_per_newton(); cap = aperture_cap().
inline double hydraulic_aperture(const ApertureLaw& law, double alpha_n, double fn, double opening,
                                 double cap) {
  const double e = fn > 0 ? law.e_res + (law.e_ini - law.e_res) * std::exp(-alpha_n * fn) // III.11
                          : law.e_ini + std::max(opening, 0.0);
  return std::min(e, cap);
}

} // namespace rl
