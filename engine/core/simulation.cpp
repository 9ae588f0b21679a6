// The Simulation: construction, the step loop, the critical step and the ledger. Each stage has
// its own file (rebuild.cpp, contact_stage.cpp, bond_stage.cpp, wall_stage.cpp,
// integrate_stage.cpp, clump_stage.cpp; deactivation.cpp).
#include "core/simulation.hpp"
#include "bond/bond_registry.hpp"
#include "contact/registry.hpp"
#include "core/error.hpp"
#include "core/stage_util.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <sstream>

namespace rl {

using namespace stage;

Simulation::Simulation(Scene scene) : scene_(std::move(scene)) {
  auto& opt = scene_.options;
  auto& P = scene_.particles;
  if (opt.dim != 2 && opt.dim != 3)
    throw SceneError("dimension must be 2 or 3, got " + std::to_string(opt.dim));
  if (scene_.materials.empty()) throw SceneError("the scene has no material");
  if (opt.threads > 0) omp_set_num_threads(opt.threads);

  // Contact parameters for every pair of materials, with the law resolved by name.
  const std::size_t nm = scene_.materials.size();
  pair_params_.resize(nm * nm);
  for (std::size_t a = 0; a < nm; ++a) {
    const auto& ma = scene_.materials[a];
    if (!(ma.density > 0)) throw SceneError("material '" + ma.name + "': density must be > 0");
    if (!(ma.kn > 0) || !(ma.ks >= 0))
      throw SceneError("material '" + ma.name + "': kn must be > 0 and ks >= 0");
    if (!(ma.friction >= 0)) throw SceneError("material '" + ma.name + "': friction must be >= 0");
    const int model = contact_model_index(ma.contact_model);
    if (model < 0)
      throw SceneError("material '" + ma.name + "': unknown contact model '" + ma.contact_model +
                       "' (known: " + contact_model_names() + ")");
    for (std::size_t b = 0; b < nm; ++b)
      pair_params_[a * nm + b] = combine(ma, scene_.materials[b], std::uint8_t(model));
  }
  double rmin = 1e300, rsum = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!(P.radius[i] > 0))
      throw SceneError("particle " + std::to_string(P.id[i]) + ": radius must be > 0");
    if (P.material[i] < 0 || std::size_t(P.material[i]) >= nm)
      throw SceneError("particle " + std::to_string(P.id[i]) + ": material index out of range");
    if (!finite(P.pos[i]) || !finite(P.vel[i]) || !finite(P.omega[i]))
      throw SceneError("particle " + std::to_string(P.id[i]) + ": position or velocity not finite");
    if (opt.dim == 2) {
      P.pos[i].z = P.vel[i].z = 0;
      P.omega[i].x = P.omega[i].y = 0;
    }
    rmin = std::min(rmin, P.radius[i]);
    rsum += P.radius[i];
  }
  for (auto& w : scene_.walls) {
    if (!(w.contact.kn > 0)) throw SceneError("wall '" + w.name + "': kn must be > 0");
    if (norm(w.normal) == 0)
      throw SceneError("wall '" + w.name + "': normal/axis must be non-zero");
    w.normal = normalized(w.normal);
    if (w.shape == WallShape::Rectangle && !(w.half_u > 0 && w.half_v > 0))
      throw SceneError("wall '" + w.name + "': a rectangle needs positive half extents");
    if (w.shape == WallShape::Cylinder && !(w.radius > 0))
      throw SceneError("wall '" + w.name + "': a cylinder needs a positive radius");
    // Orthonormal in-plane axes (rectangles keep theirs if given consistently).
    Vec3 u = w.u - w.normal * dot(w.u, w.normal);
    if (norm(u) < 1e-9)
      u = std::abs(w.normal.x) < 0.9 ? cross(w.normal, {1, 0, 0}) : cross(w.normal, {0, 1, 0});
    w.u = normalized(u);
    w.v = cross(w.normal, w.u);
  }
  const double rmean = P.size() ? rsum / double(P.size()) : 1;
  skin_ = opt.skin > 0 ? opt.skin : 0.15 * rmean;
  (void)rmin;

  for (const auto& g : scene_.bond_groups)
    if (!(g.kn > 0) || !(g.ks >= 0))
      throw SceneError("bond group '" + g.name + "': kn must be > 0 and ks >= 0");
  {
    BondList& B = scene_.bonds;
    std::vector<std::uint8_t> checked(scene_.bond_groups.size() * kBondModelCount, 0);
    for (std::size_t b = 0; b < B.size(); ++b) {
      if (B.i[b] >= P.size() || B.j[b] >= P.size() || B.i[b] == B.j[b])
        throw SceneError("bond " + std::to_string(b) + ": particle index out of range");
      if (B.group[b] >= scene_.bond_groups.size())
        throw SceneError("bond " + std::to_string(b) + ": unknown group");
      if (B.model[b] >= kBondModelCount)
        throw SceneError("bond " + std::to_string(b) + ": unknown model");
      if (B.i[b] > B.j[b]) std::swap(B.i[b], B.j[b]);
      std::uint8_t& seen = checked[B.group[b] * kBondModelCount + B.model[b]];
      if (seen) continue;
      seen = 1;
      const BondParams& g = scene_.bond_groups[B.group[b]];
      if (const std::string e = check_bond_params(B.model[b], g); !e.empty())
        throw SceneError("bond group '" + g.name + "' (model " + bond_model_name(B.model[b]) +
                         "): " + e);
    }
    B.force.assign(B.size(), Vec3{});
    B.torque_i.assign(B.size(), Vec3{});
    B.torque_j.assign(B.size(), Vec3{});
  }
  {
    const Clumps& K = scene_.clumps;
    if (K.size() > 0 && opt.dim != 3) throw SceneError("clumps need dimension 3");
    if (K.size() > 0 && K.first.size() != K.size() + 1)
      throw SceneError("clumps: inconsistent member lists");
    for (std::uint32_t m : K.members)
      if (m >= P.size() || !(P.flags[m] & kClumpMember))
        throw SceneError("clumps: a member is not a clump particle");
  }
  clump_acc_.assign(scene_.clumps.size(), Vec3{});
  clump_of_.assign(P.size(), -1);
  for (std::size_t c = 0; c < scene_.clumps.size(); ++c)
    for (std::uint32_t e = scene_.clumps.first[c]; e < scene_.clumps.first[c + 1]; ++e)
      clump_of_[scene_.clumps.members[e]] = std::int32_t(c);
  // Dashpots of clump members on the members' own mass shares (SceneOptions::dashpot_member_mass).
  if (opt.dashpot_member_mass && scene_.clumps.size() > 0) {
    const Clumps& K = scene_.clumps;
    dashpot_mass_ = P.mass;
    for (std::size_t c = 0; c < K.size(); ++c) {
      double v = 0;
      for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e)
        v += std::pow(P.radius[K.members[e]], 3);
      for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e)
        dashpot_mass_[K.members[e]] = K.mass[c] * std::pow(P.radius[K.members[e]], 3) / v;
    }
  }
  acc_prev_.assign(P.size(), Vec3{});
  alpha_prev_.assign(P.size(), Vec3{});
  wall_contacts_.resize(scene_.walls.size());
  wall_shift_.assign(scene_.walls.size(), 0);
  for (auto& m : scene_.meshes) // weld, normals, grid index; throws SceneError
    if (!m.prepared()) m.prepare();
  mesh_contacts_.resize(scene_.meshes.size());
  rebuild();
  compute_critical_dt(true);
  stiffness_changed(); // the stiffnesses the critical step was computed with
  if (opt.time_step > 0) {
    set_time_step(opt.time_step);
  } else {
    if (!(opt.safety_factor > 0 && opt.safety_factor <= 1))
      throw SceneError("safety_factor must be in (0, 1], got " + fmt_g(opt.safety_factor));
    dt_ = opt.safety_factor * dt_critical_;
  }
  init_deactivation();
}

void Simulation::set_time_step(double dt) {
  if (!(dt > 0)) throw SceneError("time_step must be > 0, got " + fmt_g(dt));
  if (dt > dt_critical_)
    throw SceneError(
        "time_step " + fmt_g(dt) + " s is above the critical step " + fmt_g(dt_critical_) +
        " s (min over particles of sqrt(m/k), translation and rotation); use at most " +
        fmt_g(dt_critical_) + " s or set safety_factor instead");
  dt_ = dt;
}

void Simulation::set_reference() {
  scene_.particles.ref_pos = scene_.particles.pos;
}

void Simulation::compute_critical_dt(bool initial) {
  const auto& P = scene_.particles;
  const std::size_t n = P.size();
  std::vector<double> kt(n, 0), kr(n, 0);
  const auto& C = contacts_;
  for (std::size_t p = 0; p < C.size(); ++p) {
    const auto i = C.i[p], j = C.j[p];
    const double rs = P.radius[i] + P.radius[j];
    if (C.bonded[p] || norm2(P.pos[j] - P.pos[i]) >= rs * rs) continue;
    const ContactParams cp = params(P.material[i], P.material[j]);
    kt[i] += cp.kn, kt[j] += cp.kn;
    kr[i] += cp.ks * P.radius[i] * P.radius[i];
    kr[j] += cp.ks * P.radius[j] * P.radius[j];
  }
  const BondList& B = scene_.bonds;
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto i = B.i[b], j = B.j[b];
    // The pair's own stiffness (a parallel bond: grains and cement together, bond_registry.hpp).
    const BondStiffness k =
        bond_stiffness(B.model[b], scene_.bond_groups[B.group[b]], P.radius[i], P.radius[j]);
    kt[i] += k.kn, kt[j] += k.kn;
    kr[i] += k.ks * P.radius[i] * P.radius[i] + k.kr;
    kr[j] += k.ks * P.radius[j] * P.radius[j] + k.kr;
  }
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    const Wall& wall = scene_.walls[w];
    for (auto i : wall_contacts_[w].particle) {
      if (wall_gap(wall, P.pos[i], P.radius[i]) >= 0) continue;
      kt[i] += wall.contact.kn;
      kr[i] += wall.contact.ks * P.radius[i] * P.radius[i];
    }
  }
  for (std::size_t w = 0; w < scene_.meshes.size(); ++w) { // each merged mesh contact: a spring
    const MeshWall& mesh = scene_.meshes[w];
    const MeshContacts& mc = mesh_contacts_[w];
    for (std::size_t c = 0; c < mc.particle.size(); ++c) {
      const auto i = mc.particle[c];
      kt[i] += mc.count[c] * mesh.contact.kn;
      kr[i] += mc.count[c] * mesh.contact.ks * P.radius[i] * P.radius[i];
    }
  }
  // A particle without contacts may still meet the stiffest contact it can have.
  const std::size_t nm = scene_.materials.size();
  std::vector<double> kmax_n(nm, 0), kmax_s(nm, 0);
  for (std::size_t a = 0; a < nm; ++a) {
    for (std::size_t b = 0; b < nm; ++b) {
      kmax_n[a] = std::max(kmax_n[a], pair_params_[a * nm + b].kn);
      kmax_s[a] = std::max(kmax_s[a], pair_params_[a * nm + b].ks);
    }
    for (const auto& w : scene_.walls) {
      kmax_n[a] = std::max(kmax_n[a], w.contact.kn);
      kmax_s[a] = std::max(kmax_s[a], w.contact.ks);
    }
    for (const auto& m : scene_.meshes) {
      kmax_n[a] = std::max(kmax_n[a], m.contact.kn);
      kmax_s[a] = std::max(kmax_s[a], m.contact.ks);
    }
  }
  double best = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    if (P.flags[i] & (kFixedTranslation | kClumpMember)) continue;
    const auto m = std::size_t(P.material[i]);
    const double r2 = P.radius[i] * P.radius[i];
    const double k_t = std::max(kt[i], kmax_n[m]);
    const double k_r = std::max(kr[i], kmax_s[m] * r2);
    double d = std::sqrt(P.mass[i] / k_t);
    if (k_r > 0 && !(P.flags[i] & kFixedRotation)) d = std::min(d, std::sqrt(P.inertia[i] / k_r));
    if (d < best) best = d, crit_index_ = std::int64_t(i), crit_is_clump_ = false;
  }
  // A clump: its whole mass against the sum of its members' contact stiffnesses, and its smallest
  // moment of inertia against that stiffness at the largest lever arm.
  const Clumps& K = scene_.clumps;
  for (std::size_t c = 0; c < K.size(); ++c) {
    double ksum = 0, reach = 0, kmax = 0;
    for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e) {
      const auto m = K.members[e];
      ksum += kt[m];
      kmax = std::max(kmax, kmax_n[std::size_t(P.material[m])]);
      reach = std::max(reach, norm(K.offset[e]) + P.radius[m]);
    }
    ksum = std::max(ksum, kmax);
    const double imin = std::min({K.inertia[c].x, K.inertia[c].y, K.inertia[c].z});
    const double d =
        std::min(std::sqrt(K.mass[c] / ksum), std::sqrt(imin / (ksum * reach * reach)));
    if (d < best) best = d, crit_index_ = std::int64_t(c), crit_is_clump_ = true;
  }
  if (initial) dt_critical_ = best;
  dt_critical_now_ = best;
  if (!initial && dt_ > dt_critical_now_) ++dt_warnings_;
}

// Why the step is now above the critical one: the particle (or clump) that sets the critical
// step, with its mass and the stiffness it meets, split by source. Built only on the failure path.
std::string Simulation::time_step_diagnosis() const {
  const auto& P = scene_.particles;
  std::ostringstream o;
  o << "time step " << fmt_g(dt_) << " s is above the current critical step "
    << fmt_g(dt_critical_now_) << " s at step " << step_ << " (t = " << fmt_g(time_) << " s): ";
  if (crit_is_clump_ || crit_index_ < 0) {
    o << "clump " << crit_index_ << " sets it";
  } else {
    const auto i = std::uint32_t(crit_index_);
    double kc = 0, kb = 0, kw = 0, kw_max = 0;
    std::string wall_name;
    const auto& C = contacts_;
    for (std::size_t p = 0; p < C.size(); ++p) {
      if ((C.i[p] != i && C.j[p] != i) || C.bonded[p]) continue;
      const double rs = P.radius[C.i[p]] + P.radius[C.j[p]];
      if (norm2(P.pos[C.j[p]] - P.pos[C.i[p]]) < rs * rs)
        kc += params(P.material[C.i[p]], P.material[C.j[p]]).kn;
    }
    for (std::size_t b = 0; b < scene_.bonds.size(); ++b)
      if (scene_.bonds.i[b] == i || scene_.bonds.j[b] == i)
        kb += bond_stiffness(scene_.bonds.model[b], scene_.bond_groups[scene_.bonds.group[b]],
                             P.radius[scene_.bonds.i[b]], P.radius[scene_.bonds.j[b]])
                  .kn;
    for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
      const Wall& wall = scene_.walls[w];
      if (wall_gap(wall, P.pos[i], P.radius[i]) < 0) kw += wall.contact.kn;
      if (wall.contact.kn > kw_max) kw_max = wall.contact.kn, wall_name = wall.name;
    }
    o << "particle " << P.id[i] << " (radius " << fmt_g(P.radius[i]) << " m, mass "
      << fmt_g(P.mass[i]) << " kg) meets normal stiffness: contacts " << fmt_g(kc) << " N/m, bonds "
      << fmt_g(kb) << " N/m, walls touching " << fmt_g(kw) << " N/m";
    if (!wall_name.empty())
      o << " (stiffest wall '" << wall_name << "', k_n " << fmt_g(kw_max) << " N/m)";
  }
  o << ". A stiffness, mass or radius changed during the run (or contacts piled up): the leapfrog "
       "is unstable beyond the critical step, so the run stops here; set a smaller time_step or "
       "safety_factor";
  return o.str();
}

// Wall and bond-group stiffnesses as last seen; they may be changed between steps (lab phases,
// user code).
bool Simulation::stiffness_changed() {
  std::size_t k = 0;
  bool changed = false;
  auto see = [&](double v) {
    if (k == stiffness_seen_.size()) stiffness_seen_.push_back(v), changed = true;
    if (stiffness_seen_[k] != v) stiffness_seen_[k] = v, changed = true;
    ++k;
  };
  for (const auto& w : scene_.walls)
    see(w.contact.kn), see(w.contact.ks);
  for (const auto& g : scene_.bond_groups)
    see(g.kn), see(g.ks), see(g.kr), see(g.kn_bar), see(g.ks_bar), see(g.radius_multiplier);
  return changed;
}

void Simulation::step() {
  if (deactivation_on()) apply_wakes(); // touched by a wall last step, or on a wall that moves now
  // A stiffer wall or bond group re-evaluates the critical step at once (through a rebuild), not
  // at the next displacement-driven rebuild: by then an unstable contact may have pumped energy
  // in for thousands of steps (measured: 9,000 steps, energy x 10^4, for a floor made 10^4 x
  // stiffer under a resting sphere).
  if (stiffness_changed()) need_rebuild_ = true;
  if (!need_rebuild_) {
    double wall_max = 0;
    for (double s : wall_shift_)
      wall_max = std::max(wall_max, s);
    const double d = std::sqrt(max_disp2_);
    need_rebuild_ = 2 * d > skin_ || d + wall_max > skin_;
  }
  if (need_rebuild_) {
    rebuild();
    // The critical step is re-evaluated at each rebuild: a step now above it (a stiffer wall or
    // bond, a lighter particle set mid-run) would grow energy without bound. Stop with the cause
    // rather than run on (this used to be counted in dt_warnings() only: silent garbage).
    if (step_ > 0 && dt_ > dt_critical_now_) throw InstabilityError(time_step_diagnosis());
  }
  contact_stage();
  if (!scene_.bonds.i.empty()) bond_stage();
  if (!scene_.walls.empty()) wall_stage();
  if (!scene_.meshes.empty()) mesh_stage();
  if (fluid_) fluid_stage(); // pressures at x^n, their forces on the grains (engine/fluid)
  integrate_stage();
  if (scene_.clumps.size() > 0) clump_stage();
  if (!scene_.walls.empty()) move_walls();
  time_ += dt_;
  ++step_;
  if (deactivation_on() && step_ % check_every_ == 0) deactivation_check();
}

// Leapfrog keeps v(t + dt/2) after a step; the state at the last force evaluation t is
// v(t) = v(t + dt/2) - a(t) dt/2 and x(t) = x(t + dt) - v(t + dt/2) dt, exactly.
Vec3 Simulation::velocity(std::size_t i) const {
  const auto& P = scene_.particles;
  return started_ ? P.vel[i] - acc_prev_[i] * (0.5 * dt_) : P.vel[i];
}

Vec3 Simulation::angular_velocity(std::size_t i) const {
  const auto& P = scene_.particles;
  return started_ ? P.omega[i] - alpha_prev_[i] * (0.5 * dt_) : P.omega[i];
}

Ledger Simulation::ledger() const {
  // Kinetic (Eq. 6) and gravity terms are evaluated here, on demand, so that steps nobody
  // records do not pay for them; the cumulative terms come from the stages.
  if (!scene_.options.energy)
    throw SceneError("the energy ledger is off for this run (SceneOptions::energy = false, "
                     "[output] energy = false in a scenario): strain energy, dissipation and wall "
                     "work were not computed; turn it on to record them");
  Ledger L = acc_;
  const BodyEnergy e = body_energies();
  L.kinetic_translation = e.translation;
  L.kinetic_rotation = e.rotation;
  L.potential = e.potential;
  return L;
}

double Simulation::kinetic_energy() const {
  const BodyEnergy e = body_energies();
  return e.translation + e.rotation; // as Ledger::kinetic(), bit for bit
}

// The bodies' terms summed over fixed blocks in block order (the same for any thread count).
Simulation::BodyEnergy Simulation::body_energies() const {
  const auto& P = scene_.particles;
  const std::size_t n = P.size(), nb = blocks_of(n);
  std::vector<double> buf(3 * nb, 0.0);
#pragma omp parallel for schedule(static) if (nb > 4)
  for (std::size_t b = 0; b < nb; ++b) {
    double kt = 0, kr = 0, pot = 0;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      if (P.flags[i] & kClumpMember) continue; // counted with its clump
      const BodyEnergy e = particle_energy(i);
      kt += e.translation;
      kr += e.rotation;
      pot += e.potential;
    }
    buf[3 * b] = kt, buf[3 * b + 1] = kr, buf[3 * b + 2] = pot;
  }
  BodyEnergy sum{0, 0, 0};
  for (std::size_t b = 0; b < nb; ++b) {
    sum.translation += buf[3 * b];
    sum.rotation += buf[3 * b + 1];
    sum.potential += buf[3 * b + 2];
  }
  const Clumps& K = scene_.clumps;
  for (std::size_t c = 0; c < K.size(); ++c) {
    const BodyEnergy e = clump_energy(c);
    sum.translation += e.translation;
    sum.rotation += e.rotation;
    sum.potential += e.potential;
  }
  return sum;
}

// Potential at the ledger time: positions one step back (x(t) = x(t + dt) - v(t + dt/2) dt).
Simulation::BodyEnergy Simulation::particle_energy(std::size_t i) const {
  const auto& P = scene_.particles;
  const double back = started_ ? dt_ : 0.0;
  return {0.5 * P.mass[i] * norm2(velocity(i)), 0.5 * P.inertia[i] * norm2(angular_velocity(i)),
          -(P.mass[i] * dot(scene_.options.gravity, P.pos[i] - P.vel[i] * back))};
}

Simulation::BodyEnergy Simulation::clump_energy(std::size_t c) const {
  const Clumps& K = scene_.clumps;
  const double back = started_ ? dt_ : 0.0;
  const Vec3 Lm = started_ ? K.ang_mom[c] - K.torque[c] * (0.5 * dt_) : K.ang_mom[c];
  return {0.5 * K.mass[c] * norm2(clump_velocity(c)), 0.5 * dot(K.omega(c, Lm), Lm),
          -(K.mass[c] * dot(scene_.options.gravity, K.pos[c] - K.vel[c] * back))};
}

std::size_t Simulation::touching_contacts() const {
  std::size_t c = 0;
  for (auto t : contacts_.touching)
    c += t;
  for (const auto& w : wall_contacts_)
    for (auto t : w.touching)
      c += t;
  for (const auto& m : mesh_contacts_)
    for (auto t : m.count)
      c += t;
  return c;
}

Vec3 Simulation::clump_velocity(std::size_t c) const {
  const Clumps& K = scene_.clumps;
  return started_ ? K.vel[c] - clump_acc_[c] * (0.5 * dt_) : K.vel[c];
}

Vec3 Simulation::clump_angular_velocity(std::size_t c) const {
  const Clumps& K = scene_.clumps;
  return K.omega(c, started_ ? K.ang_mom[c] - K.torque[c] * (0.5 * dt_) : K.ang_mom[c]);
}

} // namespace rl
