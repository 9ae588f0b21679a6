// Simulation::integrate_stage: the leapfrog of free particles.
#include "core/error.hpp"
#include "core/simulation.hpp"
#include "core/stage_util.hpp"
#include "core/timer.hpp"

#include <algorithm>
#include <cmath>

namespace rl {

using namespace stage;

void Simulation::integrate_stage() {
  StageTimer timer(times_.integrate);
  auto& P = scene_.particles;
  const std::size_t n = P.size();
  const double dt = dt_;
  const Vec3 g = scene_.options.gravity;
  const double alpha = scene_.options.local_damping;
  const double gamma = scene_.options.background_damping;
  const bool two_d = scene_.options.dim == 2;
  const bool first = !started_;
  const bool ledger = scene_.options.energy; // the local-damping dissipation is a ledger term
  const std::size_t nb = blocks_of(n);
  const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
  const double vs2 = scene_.options.sleep_speed * scene_.options.sleep_speed;
  double* moved_at = sleep_on_ ? moved_at_.data() : nullptr;
  constexpr int kF = 3; // local-damping dissipation, max disp^2, sum of the new state (NaN probe)
  std::vector<double> buf(kF * nb, 0.0);

  // Local non-viscous damping (PFC): F_d = -alpha |F| sign(v), per component, against the
  // unbalanced force; it dissipates F_d . v over the step.
  auto damp = [alpha](const Vec3& f, const Vec3& v) { return local_damping_force(alpha, f, v); };

#pragma omp parallel for schedule(static) if (nb > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    double* out = &buf[kF * b];
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    double probe = 0;
    for (std::size_t i = b * kBlock; i < end; ++i) {
      Vec3 f = P.force[i];
      Vec3 t = P.torque[i];
      if (two_d) f.z = 0, t.x = 0, t.y = 0;
      if (P.flags[i] & kClumpMember) continue; // moved by its clump
      if (inert && inert[i]) continue;         // asleep or out of the domain: holds still
      if (!(P.flags[i] & kFixedTranslation)) {
        const double m = P.mass[i];
        Vec3 v_old = P.vel[i];
        Vec3 ft = f + g * m;
        if (alpha > 0) ft += damp(ft, v_old);
        const Vec3 drag = v_old * (-gamma * m);
        ft += drag;
        const Vec3 a = ft * P.inv_mass[i];
        if (first) v_old -= a * (0.5 * dt); // initial v(0) -> v(-dt/2)
        const Vec3 v_new = v_old + a * dt;
        acc_prev_[i] = a;
        if (ledger && (alpha > 0 || gamma > 0)) {
          const Vec3 fd = (alpha > 0 ? damp(f + g * m, P.vel[i]) : Vec3{}) + drag;
          out[0] -= dot(fd, (v_old + v_new) * 0.5) * dt;
        }
        P.vel[i] = v_new;
      }
      if (!(P.flags[i] & kFixedRotation)) {
        Vec3 w_old = P.omega[i];
        Vec3 tt = t;
        if (alpha > 0) tt += damp(t, w_old);
        const Vec3 tdrag = w_old * (-gamma * P.inertia[i]);
        tt += tdrag;
        const Vec3 aw = tt * P.inv_inertia[i];
        if (first) w_old -= aw * (0.5 * dt);
        const Vec3 w_new = w_old + aw * dt;
        alpha_prev_[i] = aw;
        if (ledger && (alpha > 0 || gamma > 0)) {
          const Vec3 td = (alpha > 0 ? damp(t, P.omega[i]) : Vec3{}) + tdrag;
          out[0] -= dot(td, (w_old + w_new) * 0.5) * dt;
        }
        P.omega[i] = w_new;
      }
      P.pos[i] += P.vel[i] * dt;
      if (two_d) P.pos[i].z = 0;
      if (moved_at &&
          (norm2(P.vel[i]) > vs2 || norm2(P.omega[i]) * P.radius[i] * P.radius[i] > vs2))
        moved_at[i] = time_;
      out[1] = std::max(out[1], norm2(P.pos[i] - pos_at_build_[i]));
      // NaN and Inf propagate through a sum: one test per block, the culprit searched only then.
      probe += P.pos[i].x + P.pos[i].y + P.pos[i].z + P.omega[i].x + P.omega[i].y + P.omega[i].z;
    }
    out[2] = probe;
  }
  double disp2 = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    acc_.dissipated_local += buf[kF * b];
    disp2 = std::max(disp2, buf[kF * b + 1]);
    if (!std::isfinite(buf[kF * b + 2])) {
      std::size_t i = b * kBlock;
      while (i + 1 < std::min(n, (b + 1) * kBlock) && finite(P.pos[i]) && finite(P.omega[i]))
        ++i;
      throw InstabilityError("non-finite state (NaN/Inf) of particle " + std::to_string(P.id[i]) +
                             " at step " + std::to_string(step_) + " (t = " + fmt_g(time_) +
                             " s): time step " + fmt_g(dt_) + " s, current critical step " +
                             fmt_g(dt_critical_now_) + " s; forces on it " +
                             fmt_g(norm(P.force[i])) + " N");
    }
  }
  acc_.strain = strain_now_ + frozen_strain_; // sleeping islands keep theirs
  started_ = true;
  max_disp2_ = disp2;
}

} // namespace rl
