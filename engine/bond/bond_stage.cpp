// Simulation::bond_stage and the bond bookkeeping (index_bonds, add_bond, bond_contacts).
#include "bond/bond_registry.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"
#include "core/stage_util.hpp"
#include "core/timer.hpp"

#include <algorithm>
#include <cmath>

namespace rl {

using namespace stage;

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
  if (const std::string e = check_bond_params(model, scene_.bond_groups[group]); !e.empty())
    throw SceneError("add_bond: bond group '" + scene_.bond_groups[group].name + "' (model " +
                     bond_model_name(model) + "): " + e);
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
  // strain, viscous, friction, released, first bad bond + 1, its overlap
  std::vector<double> buf(6 * nb, 0.0);
  std::vector<std::vector<Crack>> block_cracks(nb);
  const double max_ratio = scene_.options.max_overlap_ratio;
  const bool ledger = scene_.options.energy; // else the models may skip their energy terms
#pragma omp parallel for schedule(static) if (nb > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    double* out = &buf[6 * b];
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
      const double li = k.ri + 0.5 * k.gap, lj = k.rj + 0.5 * k.gap;
      k.v_rel = (P.vel[j] - cross(P.omega[j], k.n * lj)) - (P.vel[i] + cross(P.omega[i], k.n * li));
      k.w_rel = P.omega[j] - P.omega[i];
      k.w_twist = (P.omega[i] + P.omega[j]) * 0.5;
      k.m_eff = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
      k.dt = dt;
      k.ledger = ledger;
      const BondParams& g = scene_.bond_groups[B.group[q]];
      k.v_rel_now =
          g.beta_n > 0 || g.beta_s > 0 ? relative_velocity_now(i, j, k.n, li, lj) : k.v_rel;
      BondResult r;
      r.overlap = -k.gap;
      const bool intact = B.intact[q];
      dispatch_bond(B.model[q], k, g, B.state[q], intact, r);
      // The bond owns the pair, so the contact stage's overlap check does not see it: a bond far
      // softer than the contacts let two spheres pass through each other silently. Same limit,
      // on the model's measure of penetration (a sliding smooth joint may overlap its grains).
      if (r.overlap > max_ratio * std::min(k.ri, k.rj) && out[4] == 0)
        out[4] = double(q) + 1, out[5] = r.overlap;
      const bool at_centres = r.at_centres; // a sliding joint: no lever arm
      const Vec3 nb_dir = norm2(r.plane_normal) > 0 ? r.plane_normal : k.n;
      if (intact && r.broke != BreakMode::None) {
        B.intact[q] = 0;
        const double fn = dot(B.force[q], nb_dir); // on j along i->j: compression positive
        block_cracks[b].push_back(Crack{
            time_, P.pos[i] + k.n * li, nb_dir, g.radius_multiplier * std::min(k.ri, k.rj), r.broke,
            B.family[q], B.model[q], P.id[i], P.id[j], fn, norm(B.force[q] - nb_dir * fn)});
      }
      B.force[q] = r.force;
      B.torque_j[q] = (at_centres ? Vec3{} : cross(k.n * (-lj), r.force)) + r.moment;
      B.torque_i[q] = (at_centres ? Vec3{} : cross(k.n * li, -r.force)) - r.moment;
      if (ledger) {
        out[0] += r.e_strain;
        if (strain_out) strain_out[q] = r.e_strain;
        out[1] += r.de_visc;
        out[2] += r.de_fric;
        out[3] += r.e_released;
      }
    }
  }
  for (std::size_t b = 0; b < nb; ++b) {
    if (ledger) {
      strain_now_ += buf[6 * b];
      acc_.dissipated_viscous += buf[6 * b + 1];
      acc_.dissipated_friction += buf[6 * b + 2];
      acc_.dissipated_bond += buf[6 * b + 3];
    }
    cracks_.insert(cracks_.end(), block_cracks[b].begin(), block_cracks[b].end());
    if (buf[6 * b + 4] > 0) {
      const std::size_t q = std::size_t(buf[6 * b + 4] - 1);
      const auto i = B.i[q], j = B.j[q];
      const double ov = buf[6 * b + 5];
      throw InstabilityError(
          "exploding overlap at step " + std::to_string(step_) + " (t = " + fmt_g(time_) +
          " s): bonded particles " + std::to_string(P.id[i]) + " and " + std::to_string(P.id[j]) +
          " (bond " + std::to_string(q) + ", model " + bond_model_name(B.model[q]) + ", group '" +
          scene_.bond_groups[B.group[q]].name + "', k_n " +
          fmt_g(scene_.bond_groups[B.group[q]].kn) + " N/m) overlap by " + fmt_g(ov) +
          " m (a smooth joint: along its normal), more than " + fmt_g(max_ratio) +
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
