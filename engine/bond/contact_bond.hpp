// Contact bond model (CBM, PFC): a linear contact that also carries tension and shear up to
// constant strengths phi_nt (normal) and phi_s (shear); it breaks in tension when -F_n > phi_nt
// and in shear when |F_s| > phi_s. After breakage: a frictional linear contact with friction
// tan_phi_r and no tension.
#pragma once

#include "bond/bond_kernel.hpp"

#include <string_view>

namespace rl {

struct ContactBond {
  static constexpr std::string_view name = "contact_bond";

  static void compute(const BondKinematics& k, const BondParams& p, BondState& s, bool intact,
                      BondResult& r) {
    if (!intact) {
      broken_frictional(k, p, s, r);
      return;
    }
    bonded_spring(k, p, s, r);
    if (-s.fn > p.phi_nt) {
      r.broke = BreakMode::Tensile;
    } else if (norm(s.fs) > p.phi_s) {
      r.broke = BreakMode::Shear;
    }
    if (r.broke != BreakMode::None) release(k, p, s, r);
  }
};

} // namespace rl
