// Parallel bond model (PBM, Potyondy & Cundall 2004, the PBM that ch. I compares against): a
// cemented disc of radius R_bar = radius_multiplier x min(r_i, r_j) between the grains, acting in
// parallel with the grains' own linear contact. The cement carries force and moment built up
// incrementally from bonding (stiffnesses per unit area, kn_bar and ks_bar in Pa/m):
//   dF_n = kn_bar A du_n,  dF_s = -ks_bar A du_s,  dM_t = -ks_bar J dtheta_t,  dM_b = -kn_bar I
//   dtheta_b
// with A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2. It breaks when the largest stresses on its
// rim reach the strengths:
//   tension: sigma_max = -F_n / A + |M_b| R / I >= sigma_bar
//   shear:   tau_max   = |F_s| / A + |M_t| R / J >= tau_bar
// The grains' linear contact (kn, ks of the bond group, friction tan_phi_r, no tension) acts
// whenever they overlap, before and after breakage; the bond owns the pair, so it is computed
// here. For the critical step the pair presents the grains' and the cement's springs together
// (stiffness() below: kn + kn_bar A, ks + ks_bar A, and the cement's bending kn_bar I or twisting
// ks_bar J, whichever is stiffer; BondParams::kr, if a lab set it, is added on top).
//
// State: fn = cement normal force, fs = cement shear force, moment = cement moment (on j);
// aux[0] = gap at bonding (Simulation::add_bond), aux[1..3] = shear force of the grains' contact.
#pragma once

#include "bond/bond_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace rl {

struct ParallelBondSection {
  double radius, area, inertia, polar;
};

inline ParallelBondSection parallel_bond_section(const BondParams& p, double ri, double rj) {
  const double R = p.radius_multiplier * std::min(ri, rj);
  const double R2 = R * R;
  return {R, std::numbers::pi * R2, 0.25 * std::numbers::pi * R2 * R2,
          0.5 * std::numbers::pi * R2 * R2};
}

// BondParams::extra[kParallelBondWelded] = 1: while the cement is intact the grains' own spring
// acts from the bonded separation g0 (aux[0], set at bonding) in tension as in compression, with
// no slip: the grains are welded by the cement, so the intact pair has the normal stiffness
// kn + kn_bar A (and ks + ks_bar A in shear), as the slightly overlapping bonded balls of a PFC
// assembly have for small strains about their installed state (thesis ch. IV Eq. 21 gives kn,
// ks and kn_bar, ks_bar for contacting particles). Without it (0, default: the PBM of ch. I)
// the grains push only while they overlap, and a packing bonded across gaps is carried by the
// cement alone (kn_bar A ~ kn / 20 with Table 3). After breakage both conventions leave the
// compression-only Coulomb contact. Failure is judged on the cement's stresses in both.
inline constexpr int kParallelBondWelded = 0;

inline bool parallel_bond_welded(const BondParams& p) {
  return p.extra[kParallelBondWelded] != 0;
}

// The grains' linear contact of a parallel-bonded pair: compression only, Coulomb slip with
// tan_phi_r, or welded (above) while the cement is intact. Fills r.force (elastic part),
// e_strain, de_fric; shear kept in s.aux[1..3] (aux[0] is the gap at bonding, Simulation).
inline void parallel_bond_grain_contact(const BondKinematics& k, const BondParams& p, BondState& s,
                                        BondResult& r, const Vec3& vs, bool welded) {
  Vec3 fs{s.aux[1], s.aux[2], s.aux[3]};
  const double u = welded ? k.gap - s.aux[0] : k.gap;
  if (u >= 0 && !welded) {
    if (p.ks > 0) r.de_fric += 0.5 * norm2(fs) / p.ks;
    s.aux[1] = s.aux[2] = s.aux[3] = 0;
    return;
  }
  const double fn = -p.kn * u;
  const Vec3 fs_old = rotate_shear_into_plane(fs, k.n, k.w_twist, k.dt);
  fs = fs_old - vs * (p.ks * k.dt);
  const double cap = p.tan_phi_r * fn, f2 = norm2(fs);
  if (!welded && f2 > cap * cap) {
    fs *= f2 > 0 ? cap / std::sqrt(f2) : 0.0;
    r.de_fric += slip_dissipation(fs_old, fs, vs, p.ks, k.dt); // consistent with the ledger
  }
  s.aux[1] = fs.x, s.aux[2] = fs.y, s.aux[3] = fs.z;
  r.force += k.n * fn + fs;
  r.e_strain += 0.5 * fn * fn / p.kn + (p.ks > 0 ? 0.5 * norm2(fs) / p.ks : 0);
}

inline double parallel_bond_energy(const BondParams& p, const ParallelBondSection& c,
                                   const BondState& s, const Vec3& n) {
  const double mt = dot(s.moment, n);
  const Vec3 mb = s.moment - n * mt;
  double e = 0.5 * s.fn * s.fn / (p.kn_bar * c.area) + 0.5 * norm2(mb) / (p.kn_bar * c.inertia);
  if (p.ks_bar > 0)
    e += 0.5 * norm2(s.fs) / (p.ks_bar * c.area) + 0.5 * mt * mt / (p.ks_bar * c.polar);
  return e;
}

struct ParallelBond {
  static constexpr std::string_view name = "parallel_bond";

  // Intact, the grains' spring and the cement act in parallel (in compression for touching
  // grains, both ways when welded): the stiffest the pair can be.
  static BondStiffness stiffness(const BondParams& p, double ri, double rj) {
    const ParallelBondSection c = parallel_bond_section(p, ri, rj);
    return {p.kn + p.kn_bar * c.area, p.ks + p.ks_bar * c.area,
            p.kr + std::max(p.kn_bar * c.inertia, p.ks_bar * c.polar)};
  }

  static void compute(const BondKinematics& k, const BondParams& p, BondState& s, bool intact,
                      BondResult& r) {
    const double vn = dot(k.v_rel, k.n);
    const Vec3 vs = k.v_rel - k.n * vn;
    r.force = Vec3{};
    r.moment = Vec3{};
    r.e_strain = 0;
    if (intact) {
      const ParallelBondSection c = parallel_bond_section(p, k.ri, k.rj);
      // Cement: incremental force and moment, kept in the rotating bond frame; welded, the
      // normal force is taken from the gap since bonding (aux[0]) instead. An incremental normal
      // force drifts in a spinning body: v_rel is half a step older than n, so a rigid rotation
      // w reads as an opening speed L w^2 dt / 2 every step (a 5x5x5 block of 1 cm grains at
      // 10 rad/s built ~0.08 N, 1 % of Table 3's strength, per 0.01 s; tests/rockfall).
      if (parallel_bond_welded(p))
        s.fn = -p.kn_bar * c.area * (k.gap - s.aux[0]);
      else
        s.fn -= p.kn_bar * c.area * vn * k.dt;
      s.fs = rotate_shear_into_plane(s.fs, k.n, k.w_twist, k.dt) - vs * (p.ks_bar * c.area * k.dt);
      const double mt_old = dot(s.moment, k.n);
      Vec3 mb = rotate_shear_into_plane(s.moment - k.n * mt_old, k.n, k.w_twist, k.dt);
      const double wt = dot(k.w_rel, k.n);
      const Vec3 wb = k.w_rel - k.n * wt;
      mb -= wb * (p.kn_bar * c.inertia * k.dt);
      const double mt = mt_old - wt * p.ks_bar * c.polar * k.dt;
      s.moment = k.n * mt + mb;
      const double sigma = -s.fn / c.area + norm(mb) * c.radius / c.inertia;
      const double tau = norm(s.fs) / c.area + std::abs(mt) * c.radius / c.polar;
      if (sigma >= p.sigma_bar)
        r.broke = BreakMode::Tensile;
      else if (tau >= p.tau_bar)
        r.broke = BreakMode::Shear;
      if (r.broke == BreakMode::None) {
        r.force = k.n * s.fn + s.fs;
        r.moment = s.moment;
        r.e_strain = parallel_bond_energy(p, c, s, k.n);
      } else { // the cement is gone; its strain energy is released
        r.e_released = parallel_bond_energy(p, c, s, k.n);
        s.fn = 0;
        s.fs = s.moment = Vec3{};
        if (parallel_bond_welded(p)) {
          // The welded grain spring's normal part lets go too: from -kn (gap - g0) to the
          // overlap's -kn gap (or nothing); the shear's drop to the friction cap is counted by
          // the slip below.
          const double fw = -p.kn * (k.gap - s.aux[0]), fu = k.gap < 0 ? -p.kn * k.gap : 0.0;
          r.e_released += 0.5 * (fw * fw - fu * fu) / p.kn;
        }
      }
    }
    const bool welded = intact && r.broke == BreakMode::None && parallel_bond_welded(p);
    parallel_bond_grain_contact(k, p, s, r, vs, welded);
    r.intact_after = intact && r.broke == BreakMode::None;
    const Vec3 fd = bond_dashpot(k, p, true);
    r.de_visc = -0.5 * dot(s.damp + fd, k.v_rel) * k.dt;
    s.damp = fd;
    r.force += fd;
  }
};

} // namespace rl
