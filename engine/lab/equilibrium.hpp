// How close to static equilibrium an assembly is: the unbalanced-force ratio (PFC's "mean
// unbalanced force / mean contact force"), the quasi-static check of the lab tests.
#pragma once

namespace rl {

class Simulation;

// Mean |net force| over free particles divided by the mean |force| of the touching contacts,
// intact bonds and wall contacts of the last step. 0 if nothing touches.
double unbalanced_force_ratio(const Simulation& sim);

} // namespace rl
