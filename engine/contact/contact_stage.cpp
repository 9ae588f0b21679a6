// Simulation::contact_stage: particle-particle contact forces and their deterministic gather.
//
// The pair loop is instantiated twice, with and without the energy ledger
// (SceneOptions::energy): with it, every contact's strain energy, dashpot and slip dissipation
// are summed each step (ch. IV Eqs. 4-9); without it, none of that is computed or stored (the
// forces are the same, bit for bit). The parameters of the pair loop are hoisted out of it when
// the scene has one material (the common case), read per pair otherwise.
#include "contact/registry.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"
#include "core/stage_util.hpp"
#include "core/timer.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace rl {

using namespace stage;

void Simulation::contact_stage() {
  StageTimer timer(times_.contacts);
  auto& P = scene_.particles;
  auto& C = contacts_;
  const std::size_t np = C.size();
  const double dt = dt_;
  const double max_ratio = scene_.options.max_overlap_ratio;
  const double* dm = dashpot_mass();
  // With sleeping bodies only the pairs with an awake end are visited (active_pairs_).
  // (A flag, not the pointer: an empty list's data() may be null.)
  const bool use_act = any_inert_;
  const std::uint32_t* act = active_pairs_.data();
  const std::size_t na = use_act ? active_pairs_.size() : np;
  const bool ledger = scene_.options.energy;
  double* strain_out = ledger && !C.strain.empty() ? C.strain.data() : nullptr;
  const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
  const std::size_t nb = blocks_of(na);
  block_buf_.assign(4 * nb, 0.0); // strain, viscous, friction, first bad pair (+1)
  if (inert) block_wakes_.resize(std::max(block_wakes_.size(), nb));

  // Flat pointers: the loop reads them without going through the containers.
  const Vec3 *pos = P.pos.data(), *vel = P.vel.data(), *omega = P.omega.data();
  const Vec3 *acc = acc_prev_.data(), *alpha = alpha_prev_.data();
  const double* radius = P.radius.data();
  const std::int32_t* mat = P.material.data();
  const std::uint32_t *ci = C.i.data(), *cj = C.j.data();
  const std::uint8_t* bonded = C.bonded.data();
  std::uint8_t* touching = C.touching.data();
  ContactHistory* hist = C.history.data();
  Vec3 *force = C.force.data(), *ncf = C.n_cross_f.data();
  double *lever = C.lever.data(), *fn_out = C.fn.data();
  const bool one_material = scene_.materials.size() == 1;
  const ContactParams cp0 = params(0, 0);
  const double h_dt = 0.5 * dt;

  auto pairs = [&](auto ledger_flag) {
    constexpr bool kLedger = decltype(ledger_flag)::value;
#pragma omp parallel for schedule(static) if (nb > 1)
    for (std::size_t b = 0; b < nb; ++b) {
      double e_s = 0, e_v = 0, e_f = 0, bad = 0;
      const std::size_t end = std::min(na, (b + 1) * kBlock);
      for (std::size_t a = b * kBlock; a < end; ++a) {
        const std::size_t p = use_act ? act[a] : a;
        if (bonded[p]) continue; // the bond model owns this pair
        const std::uint32_t i = ci[p], j = cj[p];
        const Vec3 d = pos[j] - pos[i];
        const double ri = radius[i], rj = radius[j];
        const double rs = ri + rj;
        const double dist2 = norm2(d);
        ContactHistory& h = hist[p];
        if (dist2 >= rs * rs) {
          if (touching[p]) {
            if constexpr (kLedger) {
              // Separation: shear strain energy still stored is lost to friction, and the last
              // dashpot interval closes the trapezoid.
              const ContactParams cp = one_material ? cp0 : params(mat[i], mat[j]);
              if (cp.ks > 0) e_f += 0.5 * norm2(h.shear) / cp.ks;
              const Vec3 vrel = vel[j] - vel[i];
              e_v += -0.5 * dot(h.damp, vrel) * dt;
              if (strain_out) strain_out[p] = 0;
            }
            h = ContactHistory{};
            touching[p] = 0;
            force[p] = ncf[p] = Vec3{};
            fn_out[p] = 0;
          }
          continue;
        }
        const double dist = std::sqrt(dist2);
        ContactKinematics k;
        k.n = dist > 0 ? d / dist : Vec3{0, 0, 1};
        k.overlap = rs - dist;
        if (k.overlap > max_ratio * std::min(ri, rj) && bad == 0) bad = double(p) + 1;
        const double li = ri - 0.5 * k.overlap, lj = rj - 0.5 * k.overlap;
        const Vec3 wi = omega[i], wj = omega[j];
        const Vec3 vci = vel[i] + cross(wi, k.n * li);
        const Vec3 vcj = vel[j] - cross(wj, k.n * lj);
        k.v_rel = vcj - vci;
        k.w_twist = (wi + wj) * 0.5;
        k.m_eff = dm[i] * dm[j] / (dm[i] + dm[j]);
        k.dt = dt;
        const ContactParams& cp =
            one_material
                ? cp0
                : pair_params_[std::size_t(mat[i]) * scene_.materials.size() + std::size_t(mat[j])];
        if (cp.beta_n > 0 || cp.beta_s > 0) {
          // relative_velocity_now, inlined on the pointers
          const Vec3 wi_now = wi + alpha[i] * h_dt, wj_now = wj + alpha[j] * h_dt;
          k.v_rel_now = (vel[j] + acc[j] * h_dt - cross(wj_now, k.n * lj)) -
                        (vel[i] + acc[i] * h_dt + cross(wi_now, k.n * li));
        } else {
          k.v_rel_now = k.v_rel;
        }
        ContactResult r;
        dispatch_contact<kLedger>(cp.model, k, cp, h, r);
        touching[p] = 1;
        force[p] = r.force;
        fn_out[p] = r.fn;
        ncf[p] = cross(k.n, r.force);
        lever[2 * p] = li;
        lever[2 * p + 1] = lj;
        if constexpr (kLedger) {
          e_s += r.e_strain;
          e_v += r.de_visc;
          e_f += r.de_fric;
          if (strain_out) strain_out[p] = r.e_strain;
        }
        // An awake body touched a sleeping one: its island wakes at the start of the next step
        // (this step it holds still, as a fixed body would). A fixed particle at rest wakes none.
        if (inert && (inert[i] == kAsleep || inert[j] == kAsleep)) {
          const std::uint32_t s = inert[i] == kAsleep ? i : j, o = s == i ? j : i;
          if (inert[o] == kActive &&
              (!(P.flags[o] & kFixedTranslation) || norm2(vel[o]) > 0 || norm2(omega[o]) > 0))
            block_wakes_[b].push_back(s);
        }
      }
      block_buf_[4 * b] = e_s;
      block_buf_[4 * b + 1] = e_v;
      block_buf_[4 * b + 2] = e_f;
      block_buf_[4 * b + 3] = bad;
    }
  };
  if (ledger)
    pairs(std::true_type{});
  else
    pairs(std::false_type{});

  strain_now_ = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (inert) {
      wake_requests_.insert(wake_requests_.end(), block_wakes_[b].begin(), block_wakes_[b].end());
      block_wakes_[b].clear();
    }
    if (ledger) {
      strain_now_ += block_buf_[4 * b];
      acc_.dissipated_viscous += block_buf_[4 * b + 1];
      acc_.dissipated_friction += block_buf_[4 * b + 2];
    }
    if (block_buf_[4 * b + 3] > 0) {
      const std::size_t p = std::size_t(block_buf_[4 * b + 3] - 1);
      const auto i = C.i[p], j = C.j[p];
      const double ov = P.radius[i] + P.radius[j] - norm(P.pos[j] - P.pos[i]);
      throw InstabilityError("exploding overlap at step " + std::to_string(step_) +
                             " (t = " + fmt_g(time_) + " s): particles " + std::to_string(P.id[i]) +
                             " and " + std::to_string(P.id[j]) + " overlap by " + fmt_g(ov) +
                             " m, more than " + fmt_g(max_ratio) +
                             " of the smaller radius; time step " + fmt_g(dt_) +
                             " s vs current critical " + fmt_g(dt_critical_now_) +
                             " s — reduce the time step, the velocities or raise the stiffness");
    }
  }

  // Sleeping islands an awake body touched wake now, before the gather: their particles then sum
  // their kept pair forces with the new ones and move this step (deactivation.cpp).
  if (inert && !wake_requests_.empty()) {
    strain_now_ += apply_wakes(); // their pairs were not evaluated this step
    inert = any_inert_ ? inert_.data() : nullptr;
  }

  // Gather: each particle sums its own pairs in a fixed order (no atomics, deterministic).
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::size_t a = 0; a < n; ++a) {
    if (inert && inert[a]) continue; // asleep: keeps its last resultant, moves not
    Vec3 f{}, t{};
    for (std::uint32_t s = adj_first_[a]; s < adj_first_[a + 1]; ++s) {
      const std::uint32_t e = adj_[s], p = e >> 1, side = e & 1;
      const double sign = side ? 1.0 : -1.0; // force on j, its opposite on i
      f += C.force[p] * sign;
      t -= C.n_cross_f[p] * C.lever[2 * p + side];
    }
    P.force[a] = f;
    P.torque[a] = t;
  }
}

} // namespace rl
