// The verification probes: each measures one quantity with a known analytic answer.
#pragma once

#include "lab/probe.hpp"

#include <cstdint>
#include <memory>

namespace rl {

// Normal impact between particle `a` and particle `b` (b >= 0) or wall `wall` (b < 0):
// coefficient of restitution -v_out/v_in of the first impact and the contact duration, against
// the linear spring-dashpot solution e = exp(-pi zeta / sqrt(1 - zeta^2)),
// t_c = pi / sqrt(k/m* (1 - zeta^2)). Counts impacts.
std::unique_ptr<Probe> make_impact_probe(std::size_t a, long b, long wall);

// A sphere launched sliding on a plane wall: rolling begins at t = 2 v0 / (7 mu g) with speed
// 5 v0 / 7.
std::unique_ptr<Probe> make_rolling_probe(std::size_t particle, std::size_t wall);

// A sphere on a plane wall with gravity at angle theta to its normal: rolls with a = 5/7 g sin
// theta when mu >= 2/7 tan theta, else slides with a = g (sin theta - mu cos theta).
std::unique_ptr<Probe> make_incline_probe(std::size_t particle, std::size_t wall,
                                          double settle_time);

// Particles settling on a floor wall: the floor carries the total weight once at rest. Ends the
// run when the kinetic energy per particle falls below `ke_per_particle` (J) after `min_time`.
std::unique_ptr<Probe> make_settle_probe(std::size_t floor, double ke_per_particle,
                                         double min_time);

// The energy ledger's closure (Eq. 4): max deviation of the ledger total from its initial value
// and its drift, relative to the largest kinetic energy of the run.
std::unique_ptr<Probe> make_ledger_probe();

} // namespace rl
