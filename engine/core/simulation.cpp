#include "core/simulation.hpp"

#include "bond/bond_registry.hpp"
#include "contact/registry.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace rl {

namespace {

// Reductions run over fixed blocks of items, summed in block order afterwards: the result is the
// same for any thread count.
constexpr std::size_t kBlock = 1024;

std::size_t blocks_of(std::size_t n) {
  return (n + kBlock - 1) / kBlock;
}

// Local non-viscous damping (PFC): F_d = -alpha |F| sign(v), per component, against the
// unbalanced force F.
Vec3 local_damping_force(double alpha, const Vec3& f, const Vec3& v) {
  Vec3 d;
  for (int a = 0; a < 3; ++a)
    d[a] = v[a] == 0 ? 0 : -alpha * std::abs(f[a]) * (v[a] > 0 ? 1 : -1);
  return d;
}

std::string fmt_g(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

} // namespace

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
    for (std::size_t b = 0; b < B.size(); ++b) {
      if (B.i[b] >= P.size() || B.j[b] >= P.size() || B.i[b] == B.j[b])
        throw SceneError("bond " + std::to_string(b) + ": particle index out of range");
      if (B.group[b] >= scene_.bond_groups.size())
        throw SceneError("bond " + std::to_string(b) + ": unknown group");
      if (B.model[b] >= kBondModelCount)
        throw SceneError("bond " + std::to_string(b) + ": unknown model");
      if (B.i[b] > B.j[b]) std::swap(B.i[b], B.j[b]);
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
    const BondParams& g = scene_.bond_groups[B.group[b]];
    const auto i = B.i[b], j = B.j[b];
    kt[i] += g.kn, kt[j] += g.kn;
    kr[i] += g.ks * P.radius[i] * P.radius[i] + g.kr;
    kr[j] += g.ks * P.radius[j] * P.radius[j] + g.kr;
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
        kb += scene_.bond_groups[scene_.bonds.group[b]].kn;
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

void Simulation::rebuild() {
  StageTimer timer(times_.search);
  auto& P = scene_.particles;
  const std::size_t n = P.size();
  PairCandidates cand;
  build_pairs(P.pos, P.radius, skin_, scene_.options.dim, cand);

  // Carry each contact's history over from the old list (both sorted by (i, j)).
  ContactList next;
  const std::size_t np = cand.i.size();
  next.i = std::move(cand.i);
  next.j = std::move(cand.j);
  next.first = std::move(cand.first);
  next.history.assign(np, ContactHistory{});
  next.force.assign(np, Vec3{});
  next.n_cross_f.assign(np, Vec3{});
  next.lever.assign(2 * np, 0.0);
  next.fn.assign(np, 0.0);
  next.touching.assign(np, 0);
  next.bonded.assign(np, 0);
  if (deactivation_on()) next.strain.assign(np, 0.0);
  if (scene_.clumps.size() > 0) {
    // Members of one rigid clump overlap by design and never interact.
#pragma omp parallel for schedule(static) if (np > 8192)
    for (std::size_t p = 0; p < np; ++p) {
      const std::int32_t c = clump_of_[next.i[p]];
      next.bonded[p] = c >= 0 && c == clump_of_[next.j[p]];
    }
  }
  if (!scene_.bonds.i.empty()) {
    if (!bonds_indexed_) index_bonds();
#pragma omp parallel for schedule(static) if (np > 8192)
    for (std::size_t p = 0; p < np; ++p) {
      const std::uint64_t key = std::uint64_t(next.i[p]) << 32 | next.j[p];
      next.bonded[p] =
          next.bonded[p] || std::binary_search(bond_keys_.begin(), bond_keys_.end(), key);
    }
  }
  const ContactList& old = contacts_;
  if (old.size() > 0 && old.first.size() == n + 1) {
#pragma omp parallel for schedule(dynamic, 512) if (n > 2048)
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t o = old.first[i];
      const std::uint32_t oe = old.first[i + 1];
      for (std::uint32_t p = next.first[i]; p < next.first[i + 1]; ++p) {
        while (o < oe && old.j[o] < next.j[p])
          ++o;
        if (o < oe && old.j[o] == next.j[p]) {
          next.history[p] = old.history[o];
          next.touching[p] = old.touching[o];
          if (any_inert_) {
            // A sleeping pair is not re-evaluated: its last force still loads awake partners.
            next.force[p] = old.force[o];
            next.n_cross_f[p] = old.n_cross_f[o];
            next.lever[2 * p] = old.lever[2 * o];
            next.lever[2 * p + 1] = old.lever[2 * o + 1];
            next.fn[p] = old.fn[o];
            next.strain[p] = old.strain[o];
          }
        }
      }
    }
  }
  contacts_ = std::move(next);

  // Per-particle adjacency (pairs in index order) for the deterministic force gather.
  adj_first_.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    ++adj_first_[contacts_.i[p] + 1];
    ++adj_first_[contacts_.j[p] + 1];
  }
  for (std::size_t k = 0; k < n; ++k)
    adj_first_[k + 1] += adj_first_[k];
  adj_.resize(2 * np);
  {
    std::vector<std::uint32_t> fill(adj_first_.begin(), adj_first_.end() - 1);
    for (std::size_t p = 0; p < np; ++p) {
      adj_[fill[contacts_.i[p]]++] = std::uint32_t(p << 1);
      adj_[fill[contacts_.j[p]]++] = std::uint32_t(p << 1 | 1);
    }
  }

  // Wall candidates: particles within the skin of each wall, history carried over by merge.
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    const Wall& wall = scene_.walls[w];
    std::vector<std::uint8_t> near(n);
#pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t k = 0; k < n; ++k)
      near[k] = wall_gap(wall, P.pos[k], P.radius[k]) < skin_;
    WallContacts next_w;
    const WallContacts& old_w = wall_contacts_[w];
    std::size_t o = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!near[k]) continue;
      while (o < old_w.particle.size() && old_w.particle[o] < k)
        ++o;
      next_w.particle.push_back(std::uint32_t(k));
      const bool had = o < old_w.particle.size() && old_w.particle[o] == k;
      next_w.history.push_back(had ? old_w.history[o] : ContactHistory{});
      next_w.touching.push_back(had ? old_w.touching[o] : 0);
      // Forces too: a sleeping particle's contact is not re-evaluated but still loads the wall.
      next_w.force.push_back(had ? old_w.force[o] : Vec3{});
      next_w.torque.push_back(had ? old_w.torque[o] : Vec3{});
      next_w.fn.push_back(had ? old_w.fn[o] : 0.0);
      next_w.strain.push_back(had ? old_w.strain[o] : 0.0);
    }
    wall_contacts_[w] = std::move(next_w);
    wall_shift_[w] = 0;
  }
  // Mesh-wall candidates (static meshes: the particles' displacement decides the rebuild).
  for (std::size_t w = 0; w < scene_.meshes.size(); ++w)
    mesh_candidates(scene_.meshes[w], P, skin_, mesh_contacts_[w]);

  pos_at_build_ = P.pos;
  max_disp2_ = 0;
  need_rebuild_ = false;
  ++rebuilds_;
  if (any_inert_) refresh_active_sets(); // the pair list changed
  if (step_ > 0) compute_critical_dt(false);
}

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
  double* strain_out = C.strain.empty() ? nullptr : C.strain.data();
  const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
  const std::size_t nb = blocks_of(na);
  block_buf_.assign(4 * nb, 0.0); // strain, viscous, friction, first bad pair (+1)
  if (inert) block_wakes_.resize(std::max(block_wakes_.size(), nb));

#pragma omp parallel for schedule(static) if (nb > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    double e_s = 0, e_v = 0, e_f = 0, bad = 0;
    const std::size_t end = std::min(na, (b + 1) * kBlock);
    for (std::size_t a = b * kBlock; a < end; ++a) {
      const std::size_t p = use_act ? act[a] : a;
      if (C.bonded[p]) continue; // the bond model owns this pair
      const std::uint32_t i = C.i[p], j = C.j[p];
      const Vec3 d = P.pos[j] - P.pos[i];
      const double rs = P.radius[i] + P.radius[j];
      const double dist2 = norm2(d);
      ContactHistory& h = C.history[p];
      if (dist2 >= rs * rs) {
        if (C.touching[p]) {
          // Separation: shear strain energy still stored is lost to friction, and the last
          // dashpot interval closes the trapezoid.
          const ContactParams cp = params(P.material[i], P.material[j]);
          if (cp.ks > 0) e_f += 0.5 * norm2(h.shear) / cp.ks;
          const Vec3 vrel = P.vel[j] - P.vel[i];
          e_v += -0.5 * dot(h.damp, vrel) * dt;
          h = ContactHistory{};
          C.touching[p] = 0;
          C.force[p] = C.n_cross_f[p] = Vec3{};
          C.fn[p] = 0;
          if (strain_out) strain_out[p] = 0;
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      ContactKinematics k;
      k.n = dist > 0 ? d / dist : Vec3{0, 0, 1};
      k.overlap = rs - dist;
      if (k.overlap > max_ratio * std::min(P.radius[i], P.radius[j]) && bad == 0)
        bad = double(p) + 1;
      const double li = P.radius[i] - 0.5 * k.overlap, lj = P.radius[j] - 0.5 * k.overlap;
      const Vec3 vci = P.vel[i] + cross(P.omega[i], k.n * li);
      const Vec3 vcj = P.vel[j] - cross(P.omega[j], k.n * lj);
      k.v_rel = vcj - vci;
      k.w_twist = (P.omega[i] + P.omega[j]) * 0.5;
      k.m_eff = dm[i] * dm[j] / (dm[i] + dm[j]);
      k.dt = dt;
      const ContactParams cp = params(P.material[i], P.material[j]);
      k.v_rel_now =
          cp.beta_n > 0 || cp.beta_s > 0 ? relative_velocity_now(i, j, k.n, li, lj) : k.v_rel;
      ContactResult r;
      dispatch_contact(cp.model, k, cp, h, r);
      C.touching[p] = 1;
      C.force[p] = r.force;
      C.fn[p] = r.fn;
      C.n_cross_f[p] = cross(k.n, r.force);
      C.lever[2 * p] = li;
      C.lever[2 * p + 1] = lj;
      e_s += r.e_strain;
      e_v += r.de_visc;
      e_f += r.de_fric;
      if (strain_out) strain_out[p] = r.e_strain;
      // An awake body touched a sleeping one: its island wakes at the start of the next step
      // (this step it holds still, as a fixed body would). A fixed particle at rest wakes none.
      if (inert && (inert[i] == kAsleep || inert[j] == kAsleep)) {
        const std::uint32_t s = inert[i] == kAsleep ? i : j, o = s == i ? j : i;
        if (inert[o] == kActive &&
            (!(P.flags[o] & kFixedTranslation) || norm2(P.vel[o]) > 0 || norm2(P.omega[o]) > 0))
          block_wakes_[b].push_back(s);
      }
    }
    block_buf_[4 * b] = e_s;
    block_buf_[4 * b + 1] = e_v;
    block_buf_[4 * b + 2] = e_f;
    block_buf_[4 * b + 3] = bad;
  }
  strain_now_ = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (inert) {
      wake_requests_.insert(wake_requests_.end(), block_wakes_[b].begin(), block_wakes_[b].end());
      block_wakes_[b].clear();
    }
    strain_now_ += block_buf_[4 * b];
    acc_.dissipated_viscous += block_buf_[4 * b + 1];
    acc_.dissipated_friction += block_buf_[4 * b + 2];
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

void Simulation::wall_stage() {
  StageTimer timer(times_.walls);
  auto& P = scene_.particles;
  const double dt = dt_;
  const double* dm = dashpot_mass();
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    Wall& wall = scene_.walls[w];
    WallContacts& W = wall_contacts_[w];
    const std::size_t nc = W.particle.size();
    const std::size_t nb = blocks_of(nc);
    // strain, viscous, friction, work, fx, fy, fz, fn, contacts
    constexpr int kF = 9;
    std::vector<double> buf(kF * nb, 0.0);
    // Sleeping particles against a static wall: not evaluated, their last force still loads it.
    const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
    const bool skip_inert = inert && wall_static_[w];
    double* strain_out = W.strain.empty() ? nullptr : W.strain.data();
    if (inert) block_wakes_.resize(std::max(block_wakes_.size(), nb));
#pragma omp parallel for schedule(static) if (nb > 1)
    for (std::size_t b = 0; b < nb; ++b) {
      double* out = &buf[kF * b];
      const std::size_t end = std::min(nc, (b + 1) * kBlock);
      for (std::size_t c = b * kBlock; c < end; ++c) {
        const std::uint32_t i = W.particle[c];
        if (skip_inert && inert[i]) {
          if (W.touching[c]) {
            out[4] -= W.force[c].x, out[5] -= W.force[c].y, out[6] -= W.force[c].z;
            out[7] += W.fn[c];
            out[8] += 1;
          }
          continue;
        }
        ContactHistory& h = W.history[c];
        ContactKinematics k;
        if (!wall_contact(wall, P.pos[i], P.radius[i], k.n, k.overlap)) {
          if (W.touching[c]) {
            if (wall.contact.ks > 0) out[2] += 0.5 * norm2(h.shear) / wall.contact.ks;
            out[1] += -0.5 * dot(h.damp, P.vel[i] - wall.velocity) * dt;
            h = ContactHistory{};
            W.touching[c] = 0;
          }
          W.force[c] = W.torque[c] = Vec3{};
          W.fn[c] = 0;
          if (strain_out) strain_out[c] = 0;
          continue;
        }
        const double lp = P.radius[i] - 0.5 * k.overlap;
        Vec3 v_wall = wall.velocity;
        if (wall.shape == WallShape::Cylinder) v_wall -= k.n * wall.radial_velocity;
        k.v_rel = P.vel[i] - cross(P.omega[i], k.n * lp) - v_wall;
        k.w_twist = P.omega[i] * 0.5;
        k.m_eff = dm[i];
        k.dt = dt;
        k.v_rel_now = k.v_rel;
        if (wall.contact.beta_n > 0 || wall.contact.beta_s > 0) {
          const double h = 0.5 * dt;
          k.v_rel_now = P.vel[i] + acc_prev_[i] * h -
                        cross(P.omega[i] + alpha_prev_[i] * h, k.n * lp) - v_wall;
        }
        ContactResult r;
        dispatch_contact(wall.contact.model, k, wall.contact, h, r);
        W.touching[c] = 1;
        W.force[c] = r.force;
        W.torque[c] = cross(k.n * (-lp), r.force);
        W.fn[c] = r.fn;
        if (strain_out) strain_out[c] = r.e_strain;
        if (inert && inert[i] == kAsleep) block_wakes_[b].push_back(i); // a moving wall touches it
        out[0] += r.e_strain;
        out[1] += r.de_visc;
        out[2] += r.de_fric;
        out[3] += dot(r.force, v_wall) * dt;
        out[4] -= r.force.x, out[5] -= r.force.y, out[6] -= r.force.z;
        out[7] += dot(r.force, k.n);
        out[8] += 1;
      }
    }
    double sum[kF] = {};
    for (std::size_t b = 0; b < nb; ++b) {
      for (int q = 0; q < kF; ++q)
        sum[q] += buf[kF * b + q];
      if (inert) {
        wake_requests_.insert(wake_requests_.end(), block_wakes_[b].begin(), block_wakes_[b].end());
        block_wakes_[b].clear();
      }
    }
    strain_now_ += sum[0];
    acc_.dissipated_viscous += sum[1];
    acc_.dissipated_friction += sum[2];
    acc_.wall_work += sum[3];
    wall.work += sum[3];
    wall.force = {sum[4], sum[5], sum[6]};
    wall.normal_force = sum[7];
    wall.contacts = int(sum[8]);
    for (std::size_t c = 0; c < nc; ++c) { // serial, fixed order: deterministic
      if (!W.touching[c] || (inert && inert[W.particle[c]])) continue;
      P.force[W.particle[c]] += W.force[c];
      P.torque[W.particle[c]] += W.torque[c];
    }
  }
}

// Triangle-mesh walls (boundary/mesh_wall.hpp): the same contact law and ledger terms as the
// plane walls, forces added to the particles serially in candidate order.
void Simulation::mesh_stage() {
  StageTimer timer(times_.meshes);
  auto& P = scene_.particles;
  for (std::size_t w = 0; w < scene_.meshes.size(); ++w) {
    MeshWall& mesh = scene_.meshes[w];
    MeshContacts& mc = mesh_contacts_[w];
    const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
    const MeshStageSums s =
        mesh_contact_forces(mesh, P, acc_prev_, alpha_prev_, dt_, mc, dashpot_mass(), inert);
    strain_now_ += s.strain;
    acc_.dissipated_viscous += s.viscous;
    acc_.dissipated_friction += s.friction;
    mesh.force = s.force;
    mesh.normal_force = s.normal_force;
    mesh.contacts = s.contacts;
    for (std::size_t c = 0; c < mc.particle.size(); ++c) {
      if (!mc.count[c] || (inert && inert[mc.particle[c]])) continue;
      P.force[mc.particle[c]] += mc.force[c];
      P.torque[mc.particle[c]] += mc.torque[c];
    }
  }
}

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
        if (alpha > 0 || gamma > 0) {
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
        if (alpha > 0 || gamma > 0) {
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

void Simulation::move_walls() {
  const double dt = dt_;
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    Wall& wall = scene_.walls[w];
    if (wall.servo.enabled) {
      // Servo (PFC): v = G (sigma_target - sigma_measured), G = alpha A / (k_n^w N_c dt).
      const double A = wall.stress_area();
      double G = wall.servo.gain;
      if (G <= 0) G = wall.servo.alpha * A / (wall.contact.kn * std::max(1, wall.contacts) * dt);
      const double err = wall.servo.target_stress - wall.stress();
      const double vmax = wall.servo.max_velocity;
      const double v = std::clamp(G * err, -vmax, vmax);
      if (wall.shape == WallShape::Cylinder)
        wall.radial_velocity = -v;
      else
        wall.velocity = wall.normal * v;
    }
    wall.point += wall.velocity * dt;
    if (wall.shape == WallShape::Cylinder) wall.radius += wall.radial_velocity * dt;
    wall_shift_[w] += (norm(wall.velocity) + std::abs(wall.radial_velocity)) * dt;
  }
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
    see(g.kn), see(g.ks), see(g.kr);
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
  Ledger L = acc_;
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
  L.kinetic_translation = L.kinetic_rotation = L.potential = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    L.kinetic_translation += buf[3 * b];
    L.kinetic_rotation += buf[3 * b + 1];
    L.potential += buf[3 * b + 2];
  }
  const Clumps& K = scene_.clumps;
  for (std::size_t c = 0; c < K.size(); ++c) {
    const BodyEnergy e = clump_energy(c);
    L.kinetic_translation += e.translation;
    L.kinetic_rotation += e.rotation;
    L.potential += e.potential;
  }
  return L;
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

// Dashpots see the relative velocity at this step's time, v(t) ~ v(t - dt/2) + a(t - dt) dt/2 at
// the contact point (i's lever li along n, j's lj against it): this makes the damped response
// second order in dt (the half-step velocity alone makes the restitution error first order).
Vec3 Simulation::relative_velocity_now(std::uint32_t i, std::uint32_t j, const Vec3& n, double li,
                                       double lj) const {
  const auto& P = scene_.particles;
  const double h = 0.5 * dt_;
  const Vec3 wi = P.omega[i] + alpha_prev_[i] * h, wj = P.omega[j] + alpha_prev_[j] * h;
  return (P.vel[j] + acc_prev_[j] * h - cross(wj, n * lj)) -
         (P.vel[i] + acc_prev_[i] * h + cross(wi, n * li));
}

Vec3 Simulation::clump_velocity(std::size_t c) const {
  const Clumps& K = scene_.clumps;
  return started_ ? K.vel[c] - clump_acc_[c] * (0.5 * dt_) : K.vel[c];
}

Vec3 Simulation::clump_angular_velocity(std::size_t c) const {
  const Clumps& K = scene_.clumps;
  return K.omega(c, started_ ? K.ang_mom[c] - K.torque[c] * (0.5 * dt_) : K.ang_mom[c]);
}

// Rigid clumps. Forces on the members (contacts, bonds, walls: already in P.force/P.torque) are
// summed into each body with gravity; translation is leapfrog as for particles; rotation is a
// leapfrog on the angular momentum L, with the orientation advanced by the angular velocity
// evaluated at the half-step orientation (second order; bounded energy error for free rotation).
void Simulation::clump_stage() {
  StageTimer timer(times_.clumps);
  auto& P = scene_.particles;
  Clumps& K = scene_.clumps;
  const double dt = dt_, alpha = scene_.options.local_damping;
  const Vec3 g = scene_.options.gravity;
  const bool first = step_ == 0; // v(0) -> v(-dt/2), as for particles
  auto damp = [alpha](const Vec3& f, const Vec3& v) { return local_damping_force(alpha, f, v); };
  double disp2 = max_disp2_, local = 0;
  const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
  const double vs2 = scene_.options.sleep_speed * scene_.options.sleep_speed;
  for (std::size_t c = 0; c < K.size(); ++c) {
    if (inert && inert[K.members[K.first[c]]]) continue; // asleep or out: holds still
    Vec3 F = g * K.mass[c], T{};
    for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e) {
      const auto m = K.members[e];
      F += P.force[m];
      T += cross(P.pos[m] - K.pos[c], P.force[m]) + P.torque[m];
    }
    if (alpha > 0) {
      const Vec3 fd = damp(F, K.vel[c]), td = damp(T, K.omega(c));
      F += fd;
      T += td;
      local -= (dot(fd, K.vel[c]) + dot(td, K.omega(c))) * dt;
    }
    const Vec3 a = F / K.mass[c];
    if (first) {
      K.vel[c] -= a * (0.5 * dt);
      K.ang_mom[c] -= T * (0.5 * dt);
    }
    K.vel[c] += a * dt;
    K.ang_mom[c] += T * dt;
    K.force[c] = F;
    K.torque[c] = T;
    clump_acc_[c] = a;
    // Orientation: w at the current orientation, then at the half-step orientation.
    const Quat q0 = K.orientation[c];
    const Vec3 w1 = K.omega(c);
    K.orientation[c] = normalized(quat_from_rotation_vector(w1 * (0.5 * dt)) * q0);
    const Vec3 w_half = K.omega(c);
    K.orientation[c] = normalized(quat_from_rotation_vector(w_half * dt) * q0);
    K.pos[c] += K.vel[c] * dt;
    const Vec3 alpha_w = K.omega(c, T);
    for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e) {
      const auto m = K.members[e];
      const Vec3 r = rotate(K.orientation[c], K.offset[e]);
      P.pos[m] = K.pos[c] + r;
      P.vel[m] = K.vel[c] + cross(w_half, r);
      P.omega[m] = w_half;
      acc_prev_[m] = a;
      alpha_prev_[m] = alpha_w;
      disp2 = std::max(disp2, norm2(P.pos[m] - pos_at_build_[m]));
    }
    if (sleep_on_) {
      const double reach = body_reach_[P.size() + c];
      if (norm2(K.vel[c]) > vs2 || norm2(w_half) * reach * reach > vs2)
        moved_at_[P.size() + c] = time_;
    }
    if (!finite(K.pos[c]) || !finite(K.ang_mom[c]))
      throw InstabilityError("non-finite state (NaN/Inf) of clump " + std::to_string(c) +
                             " at step " + std::to_string(step_) + ": time step " + fmt_g(dt_) +
                             " s, current critical step " + fmt_g(dt_critical_now_) + " s");
  }
  acc_.dissipated_local += local;
  max_disp2_ = disp2;
}

void Simulation::index_bonds() {
  const BondList& B = scene_.bonds;
  const std::size_t n = scene_.particles.size(), nb = B.size();
  if (deactivation_on()) bond_strain_.resize(nb, 0.0);
  bond_keys_.resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
    bond_keys_[b] = std::uint64_t(B.i[b]) << 32 | B.j[b];
  std::sort(bond_keys_.begin(), bond_keys_.end());
  if (std::adjacent_find(bond_keys_.begin(), bond_keys_.end()) != bond_keys_.end())
    throw SceneError("two bonds join the same pair of particles");
  bond_adj_first_.assign(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b)
    ++bond_adj_first_[B.i[b] + 1], ++bond_adj_first_[B.j[b] + 1];
  for (std::size_t k = 0; k < n; ++k)
    bond_adj_first_[k + 1] += bond_adj_first_[k];
  bond_adj_.resize(2 * nb);
  std::vector<std::uint32_t> fill(bond_adj_first_.begin(), bond_adj_first_.end() - 1);
  for (std::size_t b = 0; b < nb; ++b) {
    bond_adj_[fill[B.i[b]]++] = std::uint32_t(b << 1);
    bond_adj_[fill[B.j[b]]++] = std::uint32_t(b << 1 | 1);
  }
  bonds_indexed_ = true;
}

std::size_t Simulation::add_bond(std::uint32_t i, std::uint32_t j, std::uint8_t model,
                                 std::uint16_t group, BondFamily family) {
  auto& P = scene_.particles;
  if (i == j || i >= P.size() || j >= P.size())
    throw SceneError("add_bond: particle index out of range");
  if (model >= kBondModelCount)
    throw SceneError("add_bond: unknown bond model index (known: " + bond_model_names() + ")");
  if (group >= scene_.bond_groups.size()) throw SceneError("add_bond: unknown bond group index");
  if (i > j) std::swap(i, j);
  BondList& B = scene_.bonds;
  B.i.push_back(i);
  B.j.push_back(j);
  B.model.push_back(model);
  B.group.push_back(group);
  B.family.push_back(family);
  B.intact.push_back(1);
  BondState st;
  const double gap = norm(P.pos[j] - P.pos[i]) - P.radius[i] - P.radius[j];
  st.aux[0] = std::max(gap, 0.0); // bonded across a gap: force-free at the start
  B.state.push_back(st);
  B.force.push_back({});
  B.torque_i.push_back({});
  B.torque_j.push_back({});
  bonds_indexed_ = false;
  need_rebuild_ = true;
  return B.size() - 1;
}

std::size_t Simulation::bond_contacts(double gap_tolerance, std::uint8_t model, std::uint16_t group,
                                      BondFamily family) {
  if (gap_tolerance > skin_)
    throw SceneError("bond_contacts: the gap tolerance must not exceed the Verlet skin (" +
                     fmt_g(skin_) + " m)");
  if (need_rebuild_ || !bonds_indexed_) rebuild();
  const auto& P = scene_.particles;
  const ContactList C = contacts_; // copy: add_bond invalidates nothing here, but stay simple
  std::size_t made = 0;
  for (std::size_t p = 0; p < C.size(); ++p) {
    if (C.bonded[p]) continue;
    const auto i = C.i[p], j = C.j[p];
    const double gap = norm(P.pos[j] - P.pos[i]) - P.radius[i] - P.radius[j];
    if (gap < gap_tolerance) {
      add_bond(i, j, model, group, family);
      ++made;
    }
  }
  index_bonds();
  rebuild();
  compute_critical_dt(true);
  if (dt_ > dt_critical_) {
    // The bonds stiffened the scene: a requested time_step above the new critical one is refused
    // (it was kept silently); a step from safety_factor follows the new critical step.
    if (scene_.options.time_step > 0)
      throw SceneError("bond_contacts: with the new bonds the critical step is " +
                       fmt_g(dt_critical_) + " s, below the requested time_step " + fmt_g(dt_) +
                       " s; use at most " + fmt_g(dt_critical_) + " s or set safety_factor");
    dt_ = scene_.options.safety_factor * dt_critical_;
  }
  return made;
}

void Simulation::bond_stage() {
  StageTimer timer(times_.bonds);
  if (!bonds_indexed_) index_bonds();
  auto& P = scene_.particles;
  BondList& B = scene_.bonds;
  const std::size_t nbond = B.size();
  const double dt = dt_;
  // With sleeping bodies only the bonds with an awake end are visited (active_bonds_).
  const bool use_act = any_inert_;
  const std::uint32_t* act = active_bonds_.data();
  const std::size_t na = use_act ? active_bonds_.size() : nbond;
  double* strain_out = bond_strain_.empty() ? nullptr : bond_strain_.data();
  const std::uint8_t* inert = any_inert_ ? inert_.data() : nullptr;
  const std::size_t nb = blocks_of(na);
  std::vector<double> buf(5 * nb, 0.0); // strain, viscous, friction, released, first bad bond + 1
  std::vector<std::vector<Crack>> block_cracks(nb);
  const double max_ratio = scene_.options.max_overlap_ratio;
#pragma omp parallel for schedule(static) if (nb > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    double* out = &buf[5 * b];
    const std::size_t end = std::min(na, (b + 1) * kBlock);
    for (std::size_t a = b * kBlock; a < end; ++a) {
      const std::size_t q = use_act ? act[a] : a;
      const std::uint32_t i = B.i[q], j = B.j[q];
      const Vec3 d = P.pos[j] - P.pos[i];
      const double dist = norm(d);
      BondKinematics k;
      k.n = dist > 0 ? d / dist : Vec3{0, 0, 1};
      k.gap = dist - P.radius[i] - P.radius[j];
      k.ri = P.radius[i];
      k.rj = P.radius[j];
      // The bond owns the pair, so the contact stage's overlap check does not see it: a bond far
      // softer than the contacts let two spheres pass through each other silently. Same limit.
      if (-k.gap > max_ratio * std::min(k.ri, k.rj) && out[4] == 0) out[4] = double(q) + 1;
      const double li = k.ri + 0.5 * k.gap, lj = k.rj + 0.5 * k.gap;
      k.v_rel = (P.vel[j] - cross(P.omega[j], k.n * lj)) - (P.vel[i] + cross(P.omega[i], k.n * li));
      k.w_rel = P.omega[j] - P.omega[i];
      k.w_twist = (P.omega[i] + P.omega[j]) * 0.5;
      k.m_eff = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
      k.dt = dt;
      const BondParams& g = scene_.bond_groups[B.group[q]];
      k.v_rel_now =
          g.beta_n > 0 || g.beta_s > 0 ? relative_velocity_now(i, j, k.n, li, lj) : k.v_rel;
      BondResult r;
      const bool intact = B.intact[q];
      dispatch_bond(B.model[q], k, g, B.state[q], intact, r);
      if (intact && r.broke != BreakMode::None) {
        B.intact[q] = 0;
        const double fn = dot(B.force[q], k.n); // on j along i->j: compression positive
        block_cracks[b].push_back(Crack{
            time_, P.pos[i] + k.n * li, k.n, g.radius_multiplier * std::min(k.ri, k.rj), r.broke,
            B.family[q], B.model[q], P.id[i], P.id[j], fn, norm(B.force[q] - k.n * fn)});
      }
      B.force[q] = r.force;
      B.torque_j[q] = cross(k.n * (-lj), r.force) + r.moment;
      B.torque_i[q] = cross(k.n * li, -r.force) - r.moment;
      out[0] += r.e_strain;
      if (strain_out) strain_out[q] = r.e_strain;
      out[1] += r.de_visc;
      out[2] += r.de_fric;
      out[3] += r.e_released;
    }
  }
  for (std::size_t b = 0; b < nb; ++b) {
    strain_now_ += buf[5 * b];
    acc_.dissipated_viscous += buf[5 * b + 1];
    acc_.dissipated_friction += buf[5 * b + 2];
    acc_.dissipated_bond += buf[5 * b + 3];
    cracks_.insert(cracks_.end(), block_cracks[b].begin(), block_cracks[b].end());
    if (buf[5 * b + 4] > 0) {
      const std::size_t q = std::size_t(buf[5 * b + 4] - 1);
      const auto i = B.i[q], j = B.j[q];
      const double ov = P.radius[i] + P.radius[j] - norm(P.pos[j] - P.pos[i]);
      throw InstabilityError(
          "exploding overlap at step " + std::to_string(step_) + " (t = " + fmt_g(time_) +
          " s): bonded particles " + std::to_string(P.id[i]) + " and " + std::to_string(P.id[j]) +
          " (bond " + std::to_string(q) + ", group '" + scene_.bond_groups[B.group[q]].name +
          "', k_n " + fmt_g(scene_.bond_groups[B.group[q]].kn) + " N/m) overlap by " + fmt_g(ov) +
          " m, more than " + fmt_g(max_ratio) +
          " of the smaller radius — the bond is too soft for the load, or the time step too large");
    }
  }
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::size_t a = 0; a < n; ++a) {
    if (inert && inert[a]) continue; // asleep: keeps its last resultant
    Vec3 f{}, t{};
    for (std::uint32_t s = bond_adj_first_[a]; s < bond_adj_first_[a + 1]; ++s) {
      const std::uint32_t e = bond_adj_[s], q = e >> 1;
      if (e & 1) {
        f += B.force[q];
        t += B.torque_j[q];
      } else {
        f -= B.force[q];
        t += B.torque_i[q];
      }
    }
    P.force[a] += f;
    P.torque[a] += t;
  }
}

std::size_t BondList::intact_count() const {
  std::size_t c = 0;
  for (auto v : intact)
    c += v;
  return c;
}

} // namespace rl
