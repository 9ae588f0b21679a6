// Deactivation: skip what the scene doesn't need (SceneOptions::sleep_speed, domain_min/max).
//
// Sleep. A body (a free particle or a rigid clump) is calm once its speed |v| and rim speed
// |w| r have stayed below sleep_speed for sleep_time. Bodies that touch or are bonded to each other
// form an island; an island whose bodies are all calm, and that touches no moving wall and no
// moving fixed particle, is put to sleep as a whole: velocities zeroed (the small kinetic energy
// left is booked as Ledger::deactivated), and from then on its particles are not integrated and
// the contacts and bonds between sleeping particles are not evaluated. Their last forces are kept:
// a sleeping heap still loads the floor it rests on, and the strain energy stored in its contacts
// stays in the ledger (frozen_strain_). A pair with an awake end is still evaluated; when it
// touches, the island wakes in the same step, before any force is summed: its particles gather
// their kept pair forces, and their bonds and wall contacts are evaluated as usual. A wall that
// starts moving wakes the islands touching it at the start of the next step (for that one step the
// wall pushes a body that holds still, as a fixed body would).
//
// Domain. A body whose centre leaves [domain_min, domain_max] is frozen where it left, its
// kinetic energy booked as deactivated, and reported (exits()); it never wakes. An awake body can
// still hit it (it acts as a fixed body).
//
// Islands are found by union-find over the touching contacts and bonds, roots being the smallest
// body index, and visited in index order: the same bodies sleep at the same step for any thread
// count. The check runs every check_every_ steps (an eighth of sleep_time), so its cost is spread.
#include "core/error.hpp"
#include "core/simulation.hpp"
#include "core/timer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rl {

namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a < b) parent[b] = a;
    if (b < a) parent[a] = b;
  }
};

bool outside(const Vec3& x, const SceneOptions& o) {
  for (int k = 0; k < (o.dim == 2 ? 2 : 3); ++k)
    if (x[k] < o.domain_min[k] || x[k] > o.domain_max[k]) return true;
  return false;
}

} // namespace

void Simulation::init_deactivation() {
  const SceneOptions& o = scene_.options;
  if (!(o.sleep_speed >= 0) || !std::isfinite(o.sleep_speed))
    throw SceneError("sleep_speed must be >= 0 m/s, got " + std::to_string(o.sleep_speed));
  if (o.sleep_speed > 0 && !(o.sleep_time > 0))
    throw SceneError("sleep_time must be > 0 s when sleep_speed is set");
  const bool domain_given = norm2(o.domain_max - o.domain_min) > 0;
  if (domain_given && !o.has_domain())
    throw SceneError("domain: every component of domain_max must exceed domain_min");
  sleep_on_ = o.sleep_speed > 0;
  if (!deactivation_on()) return;
  const auto& P = scene_.particles;
  const Clumps& K = scene_.clumps;
  const std::size_t n = P.size(), nc = K.size();
  inert_.assign(n, kActive);
  island_of_.assign(n, -1);
  moved_at_.assign(n + nc, 0.0);
  body_reach_.assign(n + nc, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    body_reach_[i] = P.radius[i];
  for (std::size_t c = 0; c < nc; ++c)
    for (std::uint32_t e = K.first[c]; e < K.first[c + 1]; ++e)
      body_reach_[n + c] = std::max(body_reach_[n + c], norm(K.offset[e]) + P.radius[K.members[e]]);
  contacts_.strain.assign(contacts_.size(), 0.0);
  for (auto& W : wall_contacts_)
    W.strain.assign(W.particle.size(), 0.0);
  bond_strain_.assign(scene_.bonds.size(), 0.0);
  wall_static_.assign(scene_.walls.size(), 0);
  // An eighth of the sleep time between checks: a body is seen calm for at least 7/8 of it.
  const double span = sleep_on_ ? o.sleep_time / 8 : 0;
  check_every_ = std::max<std::uint64_t>(1, std::uint64_t(span > 0 ? span / dt_ : 10));
  if (!sleep_on_) check_every_ = 10;
}

void Simulation::wake_all() {
  if (!any_inert_) return;
  for (std::size_t i = 0; i < inert_.size(); ++i)
    if (inert_[i] == kAsleep) wake_requests_.push_back(std::uint32_t(i));
  apply_wakes();
}

double Simulation::apply_wakes() {
  // Walls that started moving wake the sleeping particles touching them.
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    const Wall& wall = scene_.walls[w];
    const bool still =
        !wall.servo.enabled && norm2(wall.velocity) == 0 && wall.radial_velocity == 0;
    if (any_inert_ && wall_static_[w] && !still) {
      const WallContacts& W = wall_contacts_[w];
      for (std::size_t c = 0; c < W.particle.size(); ++c)
        if (W.touching[c] && inert_[W.particle[c]] == kAsleep)
          wake_requests_.push_back(W.particle[c]);
    }
    wall_static_[w] = still;
  }
  if (wake_requests_.empty()) return 0;
  StageTimer timer(times_.sleep);
  bool changed = false;
  double pair_strain = 0;
  for (std::uint32_t i : wake_requests_) {
    const std::int32_t k = island_of_[i];
    if (k < 0 || island_exited_[std::size_t(k)]) continue;
    for (std::uint32_t m : islands_[std::size_t(k)]) {
      inert_[m] = kActive;
      island_of_[m] = -1;
      moved_at_[m] = time_; // calm again only after a full sleep_time
      if (clump_of_[m] >= 0) moved_at_[inert_.size() + std::size_t(clump_of_[m])] = time_;
    }
    asleep_count_ -= islands_[std::size_t(k)].size();
    islands_[std::size_t(k)].clear();
    island_strain_[std::size_t(k)] = 0;
    pair_strain += island_pair_strain_[std::size_t(k)];
    island_pair_strain_[std::size_t(k)] = 0;
    ++wake_events_;
    changed = true;
  }
  wake_requests_.clear();
  if (changed) refresh_active_sets();
  return pair_strain;
}

void Simulation::refresh_active_sets() {
  any_inert_ = asleep_count_ + exited_count_ > 0;
  // Islands are only appended; once none is asleep or out the list starts again.
  if (!any_inert_) {
    islands_.clear();
    island_strain_.clear();
    island_pair_strain_.clear();
    island_exited_.clear();
  }
  frozen_strain_ = 0;
  for (double e : island_strain_)
    frozen_strain_ += e;
  active_pairs_.clear();
  active_bonds_.clear();
  if (!any_inert_) return;
  const auto& C = contacts_;
  for (std::size_t p = 0; p < C.size(); ++p)
    if (inert_[C.i[p]] == kActive || inert_[C.j[p]] == kActive)
      active_pairs_.push_back(std::uint32_t(p));
  const BondList& B = scene_.bonds;
  for (std::size_t q = 0; q < B.size(); ++q)
    if (inert_[B.i[q]] == kActive || inert_[B.j[q]] == kActive)
      active_bonds_.push_back(std::uint32_t(q));
}

// Puts one island to sleep (state kAsleep) or takes it out of the domain (kExited): the kinetic
// energy the ledger would count now, and the leapfrog offset of its potential, are booked as
// deactivated; the strain energy of its contacts and bonds is frozen with it.
void Simulation::sleep_island(const std::vector<std::uint32_t>& members, std::uint8_t state) {
  auto& P = scene_.particles;
  Clumps& K = scene_.clumps;
  const std::size_t k = islands_.size();
  double removed = 0;
  // The ledger's kinetic and gravity terms before minus after (the potential moves with the
  // velocity through the leapfrog's one-step-back position).
  auto taken = [](const BodyEnergy& a, const BodyEnergy& b) {
    return a.translation + a.rotation + a.potential - (b.translation + b.rotation + b.potential);
  };
  for (std::uint32_t i : members) {
    inert_[i] = state;
    island_of_[i] = std::int32_t(k);
  }
  for (std::uint32_t i : members) {
    const std::int32_t c = clump_of_[i];
    if (c >= 0) {
      if (K.members[K.first[std::size_t(c)]] != i) continue; // once per clump, at its first member
      const std::size_t cc = std::size_t(c);
      const BodyEnergy before = clump_energy(cc);
      K.vel[cc] = K.ang_mom[cc] = K.force[cc] = K.torque[cc] = clump_acc_[cc] = Vec3{};
      for (std::uint32_t e = K.first[cc]; e < K.first[cc + 1]; ++e) {
        const auto m = K.members[e];
        P.vel[m] = P.omega[m] = acc_prev_[m] = alpha_prev_[m] = Vec3{};
      }
      removed += taken(before, clump_energy(cc));
      continue;
    }
    const BodyEnergy before = particle_energy(i);
    P.vel[i] = P.omega[i] = acc_prev_[i] = alpha_prev_[i] = Vec3{};
    removed += taken(before, particle_energy(i));
  }
  // Strain frozen with the island: its pairs with another inert end, its bonds likewise, and its
  // contacts with static walls and meshes (all evaluated in the step that just ended).
  double strain = 0;
  const auto& C = contacts_;
  for (std::uint32_t i : members)
    for (std::uint32_t s = adj_first_[i]; s < adj_first_[i + 1]; ++s) {
      const std::uint32_t p = adj_[s] >> 1;
      const std::uint32_t o = (adj_[s] & 1) ? C.i[p] : C.j[p];
      // Count a pair inside the island once (at its smaller index); a pair with an older inert
      // body (asleep or out) belongs to the island that comes later, this one.
      if (C.bonded[p] || !C.touching[p] || inert_[o] == kActive) continue;
      if (island_of_[o] == std::int32_t(k) && o < i) continue;
      strain += C.strain[p];
    }
  const double pair_strain = strain;
  if (!bond_strain_.empty())
    for (std::uint32_t i : members)
      for (std::uint32_t s = bond_adj_first_[i]; s < bond_adj_first_[i + 1]; ++s) {
        const std::uint32_t q = bond_adj_[s] >> 1;
        const auto& B = scene_.bonds;
        const std::uint32_t o = (bond_adj_[s] & 1) ? B.i[q] : B.j[q];
        if (inert_[o] == kActive || (island_of_[o] == std::int32_t(k) && o < i)) continue;
        strain += bond_strain_[q];
      }
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    if (!wall_static_[w]) continue;
    const WallContacts& W = wall_contacts_[w];
    for (std::size_t c = 0; c < W.particle.size(); ++c)
      if (W.touching[c] && island_of_[W.particle[c]] == std::int32_t(k)) strain += W.strain[c];
  }
  for (const auto& mc : mesh_contacts_)
    for (std::size_t c = 0; c < mc.particle.size(); ++c)
      if (mc.count[c] && island_of_[mc.particle[c]] == std::int32_t(k)) strain += mc.strain[c];
  islands_.push_back(members);
  island_strain_.push_back(strain);
  island_pair_strain_.push_back(pair_strain);
  island_exited_.push_back(state == kExited);
  acc_.deactivated += removed;
  if (state == kAsleep) {
    asleep_count_ += members.size();
    ++sleep_events_;
  } else {
    exited_count_ += members.size();
  }
  any_inert_ = true;
}

void Simulation::deactivation_check() {
  StageTimer timer(times_.sleep);
  const auto& P = scene_.particles;
  const Clumps& K = scene_.clumps;
  const SceneOptions& o = scene_.options;
  const std::size_t n = P.size(), nc = K.size();
  auto body = [&](std::uint32_t i) {
    return clump_of_[i] >= 0 ? std::uint32_t(n + std::size_t(clump_of_[i])) : i;
  };
  auto fixed = [&](std::uint32_t i) { return (P.flags[i] & kFixedTranslation) != 0; };
  auto moving_fixed = [&](std::uint32_t i) { return norm2(P.vel[i]) > 0 || norm2(P.omega[i]) > 0; };
  bool changed = false;

  // 1. Bodies that left the domain (free particles by centre, clumps by centre of mass).
  if (o.has_domain()) {
    for (std::uint32_t i = 0; i < n; ++i) {
      if (inert_[i] != kActive || clump_of_[i] >= 0 || fixed(i) || !outside(P.pos[i], o)) continue;
      exits_.push_back({time_, P.id[i], -1, P.pos[i], velocity(i)});
      sleep_island({i}, kExited);
      changed = true;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const std::uint32_t m0 = K.members[K.first[c]];
      if (inert_[m0] != kActive || !outside(K.pos[c], o)) continue;
      exits_.push_back({time_, P.id[m0], std::int64_t(c), K.pos[c], clump_velocity(c)});
      sleep_island(std::vector<std::uint32_t>(K.members.begin() + K.first[c],
                                              K.members.begin() + K.first[c + 1]),
                   kExited);
      changed = true;
    }
  }

  // 2. Islands of awake bodies; those whose bodies are all calm go to sleep.
  if (sleep_on_) {
    const std::size_t nbody = n + nc;
    UnionFind uf(nbody);
    std::vector<std::uint8_t> held(nbody, 0); // kept awake: not calm, or driven
    auto link = [&](std::uint32_t i, std::uint32_t j) {
      // A fixed particle is ground: it joins no island, and keeps awake what it drives.
      if (fixed(i) || fixed(j)) {
        if (fixed(i) && moving_fixed(i)) held[body(j)] = 1;
        if (fixed(j) && moving_fixed(j)) held[body(i)] = 1;
        return;
      }
      uf.join(body(i), body(j));
    };
    const auto& C = contacts_;
    for (std::size_t p = 0; p < C.size(); ++p) {
      if (C.bonded[p] || !C.touching[p]) continue;
      const auto i = C.i[p], j = C.j[p];
      if (inert_[i] != kActive || inert_[j] != kActive) {
        // Touching a sleeping or exited body: a wake is pending, or it acts as ground.
        if (inert_[i] == kAsleep || inert_[j] == kAsleep) held[body(i)] = held[body(j)] = 1;
        continue;
      }
      link(i, j);
    }
    const BondList& B = scene_.bonds;
    for (std::size_t q = 0; q < B.size(); ++q)
      if (inert_[B.i[q]] == kActive && inert_[B.j[q]] == kActive) link(B.i[q], B.j[q]);
    for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
      if (wall_static_[w]) continue;
      const WallContacts& W = wall_contacts_[w];
      for (std::size_t c = 0; c < W.particle.size(); ++c)
        if (W.touching[c]) held[body(W.particle[c])] = 1;
    }
    for (std::uint32_t i = 0; i < n; ++i)
      if (fixed(i) && clump_of_[i] < 0) held[i] = 1; // fixed particles themselves never sleep
    for (std::size_t b = 0; b < nbody; ++b)
      if (time_ - moved_at_[b] < o.sleep_time) held[b] = 1;
    std::vector<std::uint8_t> root_held(nbody, 0);
    for (std::uint32_t b = 0; b < nbody; ++b)
      if (held[b]) root_held[uf.find(b)] = 1;
    std::vector<std::int32_t> island_at_root(nbody, -1);
    std::vector<std::vector<std::uint32_t>> sleepers;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (inert_[i] != kActive) continue;
      const std::uint32_t r = uf.find(body(i));
      if (root_held[r]) continue;
      if (island_at_root[r] < 0) {
        island_at_root[r] = std::int32_t(sleepers.size());
        sleepers.emplace_back();
      }
      sleepers[std::size_t(island_at_root[r])].push_back(i);
    }
    for (const auto& members : sleepers)
      sleep_island(members, kAsleep);
    changed = changed || !sleepers.empty();
  }
  if (changed) refresh_active_sets();
}

} // namespace rl
