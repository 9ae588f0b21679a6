// Micro-parameters from macro ones (ch. I Sect. 3.1). These are the thesis' starting-point
// relations; the thesis then adjusts E_c, k_r, the strengths and frictions by trial tests.
//   Eq. 6:  k_n = 4 E_c R,  k_s = k_r k_n      (R: mean radius of the two grains in contact)
//   Eq. 7:  phi_nt = 4 sigma_c R^2,  phi_s = 4 tau_c R^2
// The thesis calls k_r "the ratio of normal and shear stiffness" but writes k_s = k_r k_n; we
// follow the equation (k_r = 1 in the thesis, where both readings agree).
#pragma once

#include "bond/bond.hpp"
#include "bond/parallel_bond.hpp"

#include <numbers>

namespace rl::calib {

inline double normal_stiffness(double E_c, double R) {
  return 4 * E_c * R;
} // Eq. 6
inline double shear_stiffness(double kn, double k_r) {
  return k_r * kn;
} // Eq. 6
inline double contact_modulus(double kn, double R) {
  return kn / (4 * R);
} // Eq. 6 inverted
inline double tensile_strength(double sigma_c, double R) {
  return 4 * sigma_c * R * R;
} // Eq. 7
inline double shear_strength(double tau_c, double R) {
  return 4 * tau_c * R * R;
} // Eq. 7

// Sets kn, ks of a bond group from E_c and k_r (Eq. 6) and the strengths from sigma_c, tau_c
// (Eq. 7), for grains of mean radius R.
inline void apply_eq6_eq7(BondParams& p, double E_c, double k_r, double sigma_c, double tau_c,
                          double R) {
  p.kn = normal_stiffness(E_c, R);
  p.ks = shear_stiffness(p.kn, k_r);
  p.phi_nt = tensile_strength(sigma_c, R);
  p.phi_s = shear_strength(tau_c, R);
}

// Rotational stiffness of the stiffest parallel bond (largest grains r_max): kn_bar I, the
// bending stiffness the engine's critical time step must see (BondParams::kr).
inline double parallel_bond_kr(const BondParams& p, double r_max) {
  const ParallelBondSection c = parallel_bond_section(p, r_max, r_max);
  return p.kn_bar * c.inertia;
}

} // namespace rl::calib
