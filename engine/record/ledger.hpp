// The energy ledger (thesis ch. IV Eqs. 4-7): E_k + E_s + E_b + E_f = W_0, extended with the work
// that moving walls put in. All terms in J.
#pragma once

namespace rl {

struct Ledger {
  double kinetic_translation = 0; // 1/2 sum m v^2 (Eq. 6)
  double kinetic_rotation = 0;    // 1/2 sum I w.w (Eq. 6)
  double strain = 0;    // 1/2 sum (F_n^2/k_n + F_s^2/k_s) over contacts and wall contacts (Eq. 7)
  double potential = 0; // gravity: -sum m g.x (body work E_b of Eq. 5 as stored energy)
  double dissipated_viscous = 0;  // contact dashpots (Eqs. 8-9), cumulative
  double dissipated_friction = 0; // Coulomb slip, cumulative
  double dissipated_local = 0;    // local non-viscous and background damping, cumulative
  double dissipated_bond = 0;     // strain energy released by bond breakage, cumulative
  double wall_work = 0;           // work done on the particles by moving walls, cumulative
  // Energy taken out by deactivation (SceneOptions::sleep_speed, domain): the residual kinetic
  // energy of bodies put to sleep (their velocities are zeroed) and the kinetic energy of bodies
  // that left the domain, cumulative. Counted with the dissipation so that Eq. 4 still closes.
  double deactivated = 0;

  double kinetic() const { return kinetic_translation + kinetic_rotation; }
  double dissipated() const {
    return dissipated_viscous + dissipated_friction + dissipated_local + dissipated_bond +
           deactivated;
  }
  // Left side of Eq. 4 minus the work put in: constant for an exact integration.
  double total() const { return kinetic() + strain + potential + dissipated() - wall_work; }
};

} // namespace rl
