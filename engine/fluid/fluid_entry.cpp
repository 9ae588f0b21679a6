// The fluid network's entry into the step loop: Simulation::start_fluid builds it, step() calls
// fluid_stage() once (after the contact, bond and wall forces, before the integration).
#include "core/simulation.hpp"
#include "core/timer.hpp"
#include "fluid/fluid_network.hpp"

namespace rl {

void FluidDeleter::operator()(FluidNetwork* f) const {
  delete f;
}

void Simulation::start_fluid(const FluidSpec& spec) {
  if (fluid_) throw SceneError("fluid: start_fluid was already called for this simulation");
  if (need_rebuild_) rebuild();
  fluid_.reset(new FluidNetwork(*this, spec));
}

void Simulation::fluid_stage() {
  StageTimer timer(times_.fluid);
  fluid_->stage(*this);
}

} // namespace rl
