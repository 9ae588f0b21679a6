// Shared reduced specimens of the lab tests, built once per test process (fixed seeds).
#pragma once

#include "bond/bond.hpp"
#include "lab/specimen.hpp"

namespace rl::lab_test {

inline constexpr std::size_t kSmallCount = 400;

// Thesis Fig. 2 grades scaled to a tenth (the Table 1 forces are then rescaled by the tests
// that need stresses comparable to the thesis; see docs/TRIAXIAL.md).
inline SpecimenSpec small_spec() {
  SpecimenSpec s;
  s.count = kSmallCount;
  s.seed = 20180101;
  s.threads = 1; // the test machine is shared: no OpenMP spinning
  return s;
}

// Table 1 of ch. I for the new bond model (and the CBM's strengths/residual friction), with
// tan_phi1 / tan_phi2 read as the text says, phi2 < phi1 (Table 1 prints 0.27 / 1.7; docs).
inline BondParams table1_bond() {
  BondParams b;
  b.kn = b.ks = 1.516e9;
  b.phi_nt = 0.32e5;
  b.phi_s = 0.9e5;
  b.tan_phi1 = 1.7;
  b.tan_phi2 = 0.27;
  b.phi_ncr = 2.1e5;
  b.tan_phi_r = 0.3;
  return b;
}

inline const Specimen& small_cylinder() {
  static const Specimen s = make_specimen(small_spec());
  return s;
}

} // namespace rl::lab_test
