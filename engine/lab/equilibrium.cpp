#include "lab/equilibrium.hpp"

#include "core/simulation.hpp"

namespace rl {

double unbalanced_force_ratio(const Simulation& sim) {
  const Particles& P = sim.particles();
  double net = 0;
  std::size_t free = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.flags[i] & kFixedTranslation) continue;
    net += norm(P.force[i]);
    ++free;
  }
  double sum = 0;
  std::size_t n = 0;
  const ContactList& C = sim.contacts();
  for (std::size_t p = 0; p < C.size(); ++p)
    if (C.touching[p] && !C.bonded[p]) sum += norm(C.force[p]), ++n;
  const BondList& B = sim.bonds();
  for (std::size_t b = 0; b < B.size(); ++b) {
    const double f = norm(B.force[b]);
    if (f > 0) sum += f, ++n;
  }
  for (const auto& W : sim.wall_contacts())
    for (std::size_t c = 0; c < W.particle.size(); ++c)
      if (W.touching[c]) sum += norm(W.force[c]), ++n;
  if (n == 0 || free == 0 || sum == 0) return 0;
  return (net / double(free)) / (sum / double(n));
}

} // namespace rl
