// The fluid network's entry into the step loop: Simulation::start_fluid builds it, step() calls
// fluid_stage() once (after the contact, bond and wall forces, before the integration).
#include "core/simulation.hpp"
#include "core/stage_util.hpp"
#include "core/timer.hpp"
#include "fluid/fluid_network.hpp"

#include <cmath>

namespace rl {

void FluidDeleter::operator()(FluidNetwork* f) const {
  delete f;
}

void Simulation::start_fluid(const FluidSpec& spec) {
  if (fluid_) throw SceneError("fluid: start_fluid was already called for this simulation");
  if (need_rebuild_) rebuild();
  std::unique_ptr<FluidNetwork, FluidDeleter> net(new FluidNetwork(*this, spec));
  // The sealed pores stiffen the grains (FluidNetwork::grain_stiffness): as bond_contacts does
  // for new bonds, a step from safety_factor follows the lower critical step, a requested
  // time_step above it is refused.
  const GrainStiffness gs = net->grain_stiffness(*this);
  const double m = dt_critical_now_, f = gs.critical_step;
  const double both = 1 / std::sqrt(1 / (m * m) + 1 / (f * f));
  net->dt_before_ = dt_;
  if (dt_ > both) {
    if (scene_.options.time_step > 0)
      throw SceneError("start_fluid: with the fluid's stiffness the critical step is " +
                       stage::fmt_g(both) + " s (mechanical " + stage::fmt_g(m) + " s, fluid " +
                       stage::fmt_g(f) + " s: the sealed pores push particle " +
                       std::to_string(gs.particle) + " like a spring of " +
                       stage::fmt_g(gs.stiffness) + " N/m), below the requested time_step " +
                       stage::fmt_g(dt_) + " s; use at most that or set safety_factor");
    dt_ = scene_.options.safety_factor * both;
  }
  fluid_ = std::move(net);
}

void Simulation::fluid_stage() {
  StageTimer timer(times_.fluid);
  fluid_->stage(*this);
}

} // namespace rl
