// Errors the engine raises. A run that cannot go on stops with one of these; the message names
// the particle, step and cause so that the user can act on it.
#pragma once

#include <stdexcept>
#include <string>

namespace rl {

// Bad scene description (negative radius, unknown material, time step above critical, ...).
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run became unphysical (NaN/Inf, exploding overlap, unstable time step).
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace rl
