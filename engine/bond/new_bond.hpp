// The new bond model of ch. I (Zhang et al. 2018): a linear contact (Eqs. 1-2: secant normal
// spring k_n, incremental shear spring k_s) that carries tension up to phi_nt (Eq. 3) and shear
// up to a bilinear envelope of the normal force (Eq. 4). After breakage the pair is a frictional
// contact without tension or cohesion whose shear strength follows the residual envelope of
// Eq. 5 (the same two frictions, the same transition phi_ncr), or, as an option
// (BondParams::residual_single_friction), the single friction tan_phi_r of ch. II Eq. II.5.
//
// Compression positive: the thesis writes the tensile cut-off as "F_n = phi_nt"; with a positive
// strength phi_nt that is F_n = -phi_nt here.
//
// Note on Table 1: the text says phi_2 < phi_1, but Table 1 (and the size-effect set of Sect.
// 3.2) give tan_phi1 = 0.27 < tan_phi2 = 1.7. The equations are implemented as written; the
// parameters decide which branch is steeper.
#pragma once

#include "bond/bond_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace rl {

// Peak shear strength F_s,f of an intact bond at normal force fn (Eq. 4). Zero at or below the
// tensile cut-off; never negative (a low cohesion with tension reaches zero before -phi_nt).
inline double new_bond_peak_shear(const BondParams& p, double fn) {
  if (fn < -p.phi_nt) return 0;
  const double f = fn <= p.phi_ncr
                       ? p.phi_s + fn * p.tan_phi1
                       : p.phi_s + p.phi_ncr * (p.tan_phi1 - p.tan_phi2) + fn * p.tan_phi2;
  return std::max(f, 0.0);
}

// Residual shear strength F_s,r of a broken bond (Eq. 5, or Eq. II.5 when selected).
inline double new_bond_residual_shear(const BondParams& p, double fn) {
  if (fn <= 0) return 0;
  if (p.residual_single_friction) return fn * p.tan_phi_r; // Eq. II.5
  return fn <= p.phi_ncr ? fn * p.tan_phi1
                         : p.phi_ncr * (p.tan_phi1 - p.tan_phi2) + fn * p.tan_phi2;
}

// Broken pair: linear contact in compression only, shear capped by the residual envelope (Eq. 5).
inline void new_bond_broken(const BondKinematics& k, const BondParams& p, BondState& s,
                            BondResult& r) {
  broken_frictional_with(k, p, s, r, [&p](double fn) { return new_bond_residual_shear(p, fn); });
}

struct NewBond {
  static constexpr std::string_view name = "new_bond";

  static void compute(const BondKinematics& k, const BondParams& p, BondState& s, bool intact,
                      BondResult& r) {
    if (!intact) {
      new_bond_broken(k, p, s, r);
      return;
    }
    bonded_spring(k, p, s, r);
    if (-s.fn > p.phi_nt)
      r.broke = BreakMode::Tensile; // Eq. 3
    else if (norm(s.fs) > new_bond_peak_shear(p, s.fn))
      r.broke = BreakMode::Shear; // Eq. 4
    if (r.broke == BreakMode::None) return;
    // Release: the bond's tension and cohesion vanish at once; in compression the shear force
    // drops onto the residual envelope (Eq. 5).
    const double before = r.e_strain;
    if (r.broke == BreakMode::Tensile || k.gap >= 0) {
      s.fn = 0;
      s.fs = Vec3{};
      r.force = s.damp;
      r.e_strain = 0;
    } else {
      s.fn = -p.kn * k.gap; // the contact part: the bonding gap offset goes with the bond
      const double cap = new_bond_residual_shear(p, s.fn), f2 = norm2(s.fs);
      if (f2 > cap * cap) s.fs *= f2 > 0 ? cap / std::sqrt(f2) : 0.0;
      r.force = k.n * s.fn + s.fs + s.damp;
      r.e_strain = 0.5 * s.fn * s.fn / p.kn + (p.ks > 0 ? 0.5 * norm2(s.fs) / p.ks : 0);
    }
    r.e_released = before - r.e_strain;
    r.intact_after = false;
  }
};

} // namespace rl
