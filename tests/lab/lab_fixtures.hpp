// Shared reduced specimens of the lab tests, built once per test process (fixed seeds).
#pragma once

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

inline const Specimen& small_cylinder() {
  static const Specimen s = make_specimen(small_spec());
  return s;
}

} // namespace rl::lab_test
