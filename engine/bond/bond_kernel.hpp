// Building blocks shared by the bond models: the bonded linear spring (normal secant, shear
// incremental), its dashpots, the broken state (frictional contact, no tension) and the energy
// bookkeeping at breakage. Compression positive.
#pragma once

#include "bond/bond.hpp"
#include "contact/contact.hpp"

#include <cmath>

namespace rl {

// Normal force of a bonded spring: -k_n (gap - g0+), where g0+ = max(gap at bonding, 0) is kept
// in aux[0]: pairs bonded across a small gap start force-free, overlapping pairs keep their
// locked-in compression.
inline double bonded_normal_force(const BondKinematics& k, const BondParams& p,
                                  const BondState& s) {
  return -p.kn * (k.gap - s.aux[0]);
}

inline Vec3 bond_dashpot(const BondKinematics& k, const BondParams& p, bool shear) {
  Vec3 fd{};
  const double vn = dot(k.v_rel_now, k.n);
  if (p.beta_n > 0) fd -= k.n * (2 * p.beta_n * std::sqrt(k.m_eff * p.kn) * vn);
  if (shear && p.beta_s > 0)
    fd -= (k.v_rel_now - k.n * vn) * (2 * p.beta_s * std::sqrt(k.m_eff * p.ks));
  return fd;
}

// Intact bond: linear normal spring carrying tension, incremental shear spring (uncapped; the
// model decides on failure). Fills force, strain energy and dashpot dissipation.
inline void bonded_spring(const BondKinematics& k, const BondParams& p, BondState& s,
                          BondResult& r) {
  const double vn = dot(k.v_rel, k.n);
  const Vec3 vs = k.v_rel - k.n * vn;
  s.fn = bonded_normal_force(k, p, s);
  s.fs = rotate_shear_into_plane(s.fs, k.n, k.w_twist, k.dt) - vs * (p.ks * k.dt);
  const Vec3 fd = bond_dashpot(k, p, true);
  if (k.ledger) r.de_visc = -0.5 * dot(s.damp + fd, k.v_rel) * k.dt;
  s.damp = fd; // this step's dashpot: release() still applies it
  r.force = k.n * s.fn + s.fs + fd;
  if (k.ledger) r.e_strain = 0.5 * s.fn * s.fn / p.kn + (p.ks > 0 ? 0.5 * norm2(s.fs) / p.ks : 0);
}

// Broken bond: a frictional linear contact (no tension) whose shear is capped by cap(F_n) — the
// single residual friction tan_phi_r by default, a model's own residual envelope otherwise.
// Separated pairs carry nothing.
template <class Cap>
inline void broken_frictional_with(const BondKinematics& k, const BondParams& p, BondState& s,
                                   BondResult& r, Cap&& cap_of) {
  r.intact_after = false;
  if (k.gap >= 0) {
    if (p.ks > 0) r.de_fric += 0.5 * norm2(s.fs) / p.ks; // shear energy left at separation
    r.de_visc += -0.5 * dot(s.damp, k.v_rel) * k.dt;
    s.fn = 0;
    s.fs = s.damp = Vec3{};
    r.force = Vec3{};
    r.e_strain = 0;
    return;
  }
  const double vn = dot(k.v_rel, k.n);
  const Vec3 vs = k.v_rel - k.n * vn;
  s.fn = -p.kn * k.gap;
  const Vec3 fs_old = rotate_shear_into_plane(s.fs, k.n, k.w_twist, k.dt);
  Vec3 fs = fs_old - vs * (p.ks * k.dt);
  const double cap = cap_of(s.fn), f2 = norm2(fs);
  bool sliding = false;
  if (f2 > cap * cap) {
    fs *= cap / std::sqrt(f2);
    sliding = true;
    if (k.ledger) r.de_fric += slip_dissipation(fs_old, fs, vs, p.ks, k.dt);
  }
  s.fs = fs;
  const Vec3 fd = bond_dashpot(k, p, !sliding);
  if (k.ledger) r.de_visc += -0.5 * dot(s.damp + fd, k.v_rel) * k.dt;
  s.damp = fd;
  r.force = k.n * s.fn + fs + fd;
  if (k.ledger) r.e_strain = 0.5 * s.fn * s.fn / p.kn + (p.ks > 0 ? 0.5 * norm2(fs) / p.ks : 0);
}

inline void broken_frictional(const BondKinematics& k, const BondParams& p, BondState& s,
                              BondResult& r) {
  broken_frictional_with(k, p, s, r, [&p](double fn) { return p.tan_phi_r * fn; });
}

// The bond has just failed (r.broke set): it becomes a broken contact at once; the strain energy
// it loses in the process is released (ledger: dissipated_bond).
inline void release(const BondKinematics& k, const BondParams& p, BondState& s, BondResult& r) {
  const double before = r.e_strain;
  const double visc = r.de_visc;
  if (r.broke == BreakMode::Tensile || k.gap >= 0) {
    s.fn = 0;
    s.fs = Vec3{};
    r.force = s.damp; // the dashpot of this step still acts
    r.e_strain = 0;
  } else { // shear failure in compression: the shear force drops to the residual friction
    const double cap = p.tan_phi_r * s.fn, f2 = norm2(s.fs);
    if (f2 > cap * cap) s.fs *= cap / std::sqrt(f2);
    r.force = k.n * s.fn + s.fs + s.damp;
    r.e_strain = 0.5 * s.fn * s.fn / p.kn + (p.ks > 0 ? 0.5 * norm2(s.fs) / p.ks : 0);
  }
  r.de_visc = visc;
  r.e_released = before - r.e_strain;
  r.intact_after = false;
}

} // namespace rl
