// The fluid network of a 2D bonded disc assembly (thesis ch. III; spec
// ../shared/notes/ch3-hydraulic-fracture.md §4; docs/HYDROFRAC.md "Fluid network").
//
// HOW A LAB USES IT
//   Simulation sim(scene);                   // dimension 2: discs of unit thickness, bonds
//   ...consolidate (servo walls), then, at injection start:
//   FluidSpec f;                             // fluid/fluid_spec.hpp: every field documented
//   f.viscosity = 1e-3;  f.bulk_modulus = 2e9;                 // Pa s, Pa
//   f.aperture.e_ini = 1.5e-6;  f.aperture.e_res = 0.5e-6;     // m (Table III.2)
//   f.aperture.alpha = 0.15;                                   // 1/MPa (stress reading)
//   f.bore = Bore{{0, 0, 0}, 7.5e-3};  f.injection_rate = 1e-5;  // m, m^3/s per metre
//   f.impermeable = impermeable_band(sim.particles(), 0.01);  // the "rubber jacket"
//   sim.start_fluid(f);   // builds the network from the contacts now; throws FluidSpecError
//                         // (e.field names the FluidSpec member) or SceneError before any work
//   rl::run(sim, probes, opt);   // each step calls the network once (Simulation::step);
//                                // run() writes snapshots/fluid_NNNNNN.vtp beside each particle
//                                // snapshot, history columns (injection_pressure, ...) and the
//                                // summary.json blocks "fluid" and "borehole" (docs/OUTPUTS.md)
//   const FluidNetwork& net = *sim.fluid();
//   net.bore_pressure(); net.peak_bore_pressure(); net.balance(); net.substep_stats();
// A run whose fluid goes unstable (non-finite pressure, or above max_pressure) stops with an
// InstabilityError naming the domain, its pressure, the step and the stable fluid step.
//
// WHAT ONE CALL DOES (FluidNetwork::stage, once per mechanical step, after the contact, bond
// and wall forces at x^n and before the integration):
//   1. geometry at x^n: pipe gaps, apertures (Eq. III.11 from this step's contact and bond
//      forces), conductances C = e^3/(12 mu L) (Eq. III.3, L = R1 + R2), domain volumes V_d and
//      their change dV_d since the last call;
//   2. bonds broken this step (Simulation::cracks): the two domains of the pipe exchange
//      pressure (Eq. III.5, or the volume-weighted option); the pipe stays;
//   3. n fluid sub-steps with the geometry frozen: dp_d = (K_f/V_d)(sum q dt/n - dV_d/n)
//      (Eq. III.4), q from the pressures of the sub-step before, the bore adds Q dt/n; p >= 0;
//   4. forces of the new pressures on the boundary grains (p x chord, towards the centre).
// This is the spec's order (§4.8) with the pressure update of step n-1 moved to the start of
// step n: the apertures then use the forces at the same positions as the volumes.
//
// Topology is fixed when the network is built (spec §4.5): pipes are the bonded pairs and the
// touching pairs at that moment; no re-detection, no deletion. Results are identical for any
// thread count (per-item loops, block reductions in a fixed order); nothing is allocated per step.
#pragma once

#include "fluid/fluid_spec.hpp"

#include <cstdint>
#include <vector>

namespace rl {

class Simulation;

// Fluid volumes, m^3 per metre of thickness, accumulated since the network was built.
struct FluidBalance {
  double injected = 0; // integral of Q dt
  // sum over steps and domains of (V_d dp_d / K_f + dV_d): the fluid the network took in
  double stored = 0;
  double breakage_created = 0; // by the pressure exchanges at breakage (0 for VolumeWeighted)
  double floor_created = 0;    // by the floor at p = 0
  double drained = 0;          // into held-pressure domains (hold_pressure)
  // stored - (injected + breakage_created + floor_created - drained): round-off only
  double residual() const {
    return stored - (injected + breakage_created + floor_created - drained);
  }
  // The mass error of the model against the injected volume: what III.5 and the floor created.
  double mass_error() const { return breakage_created + floor_created; }
};

struct SubstepStats {
  std::uint32_t last = 0, max = 0; // fluid sub-steps of the last step, the most in one step
  std::uint64_t total = 0;         // over all steps
  std::uint64_t steps = 0;         // mechanical steps the network took part in
  std::uint64_t over_limit = 0;    // steps with a fixed count above the stable limit
  double stable_step = 0;          // the last step's stable fluid step, s (inf: no flow)
  double stable_step_min = 0;      // the smallest seen, s
};

// One bond breaking between two fluid domains.
struct BreakageEvent {
  std::uint64_t step;
  double time;
  std::uint32_t pipe;
  std::int32_t domain_a, domain_b; // -1: no domain on that side (nothing exchanged)
  double pa, pb, va, vb;           // before, Pa and m^3
  double p_after;                  // both domains after (if exchanged)
  double created;                  // fluid volume created by the exchange, m^3
};

// The sealed pores as springs on their grains (see FluidNetwork::grain_stiffness).
struct GrainStiffness {
  double critical_step = 0;   // s: 1/sqrt(the bound on the largest eigenvalue); inf: no free grain
  std::int64_t particle = -1; // the particle (id) that sets it
  double stiffness = 0;       // N/m: the fluid's spring on it (the engine's sqrt(m/k) convention)
};

class FluidNetwork {
public:
  // Builds the network from the simulation's current contacts and bonds (Simulation::
  // start_fluid calls this). Throws FluidSpecError or SceneError.
  FluidNetwork(const Simulation& sim, FluidSpec spec);

  // The per-step call (see the top of this file); adds the fluid forces to the particles.
  void stage(Simulation& sim);

  const FluidSpec& spec() const { return spec_; }

  // Topology. Domains 0..domains()-1; pipes 0..pipes()-1 (every contact edge of the graph).
  std::size_t domains() const { return p_.size(); }
  std::size_t pipes() const { return pi_.size(); }
  std::size_t flowing_pipes() const { return flow_pipes_; }
  std::int32_t bore_domain() const { return bore_; }
  // Domain d's polygon: particle indices corner_vertex()[c], domain_corners()[d] <= c <
  // domain_corners()[d + 1], counter-clockwise (a dangling contact appears as u v u).
  const std::vector<std::uint32_t>& domain_corners() const { return corner_first_; }
  const std::vector<std::uint32_t>& corner_vertex() const { return corner_v_; }
  std::uint32_t pipe_i(std::size_t k) const { return pi_[k]; }
  std::uint32_t pipe_j(std::size_t k) const { return pj_[k]; }
  std::int32_t pipe_domain_a(std::size_t k) const { return dom_a_[k]; } // left of i -> j
  std::int32_t pipe_domain_b(std::size_t k) const { return dom_b_[k]; } // left of j -> i
  bool pipe_flows(std::size_t k) const {
    return dom_a_[k] >= 0 && dom_b_[k] >= 0 && dom_a_[k] != dom_b_[k];
  }
  std::int32_t pipe_bond(std::size_t k) const { return bond_[k]; } // bond index, or -1

  // State (as of the last stage call, or the build).
  double pressure(std::size_t d) const { return p_[d]; }
  double volume(std::size_t d) const { return V_[d]; }
  double aperture(std::size_t k) const { return e_[k]; }
  double conductance(std::size_t k) const { return C_[k]; } // e^3/(12 mu L), m^3/(Pa s)
  // q = C (p_a - p_b) with the current pressures, m^3/s per metre, from domain a to domain b.
  double flow_rate(std::size_t k) const;
  // The fluid force the last stage added to particle i, N (zero torque: it acts through the
  // centre).
  Vec3 fluid_force(std::size_t i) const { return force_[i]; }
  double bore_pressure() const { return bore_ >= 0 ? p_[std::size_t(bore_)] : 0.0; }
  double peak_bore_pressure() const { return peak_; }
  double peak_bore_time() const { return peak_time_; }
  double injection_rate() const { return spec_.injection_rate; }
  const FluidBalance& balance() const { return bal_; }
  const SubstepStats& substep_stats() const { return sub_; }
  const std::vector<BreakageEvent>& breakage_events() const { return events_; }
  // Work done by the fluid forces on the grains so far, J per metre of thickness (not in the
  // simulation's energy ledger: add it to the ledger's total to close the energy balance).
  double work() const { return work_; }
  // The fluid is stiff: a sealed domain answers a change of its volume with dp = -K_f dV/V_d and
  // pushes each grain with p x its chord, a spring of (K_f/V_d) |chord|^2 that the mechanical
  // critical step does not see. Mass-normalised, domain d adds (K_f/V_d) h h^T (h_i = |chord_i| /
  // sqrt(m_i)); Gershgorin bounds the largest eigenvalue of the sum by max_i sum_{d at i}
  // (K_f/V_d) h_i sum_{j in d} h_j. Fixed particles are left out. Simulation::start_fluid and
  // every neighbour rebuild combine it with the mechanical step: 1/dt^2 = 1/dt_m^2 + 1/dt_f^2.
  GrainStiffness grain_stiffness(const Simulation& sim) const;
  double time_step_before_fluid() const { return dt_before_; } // the step start_fluid found, s

  // Eq. III.12 over the flowing pipes: k = sum(L e^3) / (12 V), V = the domains' total volume
  // (m^2). A square lattice's Darcy permeability is half of it (spec §5.4).
  double permeability_iii12() const;

  // Control between steps.
  void set_injection_rate(double q); // m^3/s per metre (>= 0; needs a bore if > 0)
  void set_pressure(std::size_t d, double p);
  void hold_pressure(std::size_t d, double p); // a reservoir: p stays, the flux is `drained`
  void release_pressure(std::size_t d);

private:
  void update_geometry(const Simulation& sim);
  void resolve_contacts(const Simulation& sim);
  void exchange_at_breakage(const Simulation& sim);
  void advance_pressures(const Simulation& sim, double dt);
  void apply_forces(Simulation& sim);
  [[noreturn]] void fail_unstable(const Simulation& sim, std::size_t d, std::uint32_t n,
                                  double dt) const;

  FluidSpec spec_;
  double K_ = 0, max_p_ = 0;

  // Pipes: one per contact edge (i < j), sorted by (i, j).
  std::vector<std::uint32_t> pi_, pj_;
  std::vector<std::int32_t> bond_, contact_; // bond index or -1; contact-list slot or -1
  std::vector<std::int32_t> dom_a_, dom_b_;
  std::vector<double> alpha_eff_, inv_kn_, cap_, inv_12muL_, length_;
  std::vector<double> ux_, uy_, e_, C_; // per step: unit vector i -> j, aperture, conductance
  std::vector<double> cross_;           // per step: (x_i - o) x (x_j - o), the shoelace term
  std::vector<double> fx_, fy_;         // per step: the pipe's pressure jump x its left normal
  Vec3 origin_;                         // o: the shoelace's origin, centre of the assembly
  std::vector<std::uint64_t> key_;      // (i << 32 | j), sorted: pipe lookup
  std::size_t flow_pipes_ = 0;

  // Domains: corners (CSR), each at a particle, with its incoming and outgoing half-edges
  // (2k: i -> j of pipe k, 2k + 1: j -> i).
  std::vector<std::uint32_t> corner_first_, corner_v_, corner_in_, corner_out_;
  std::vector<std::uint32_t> nb_first_, nb_pipe_,
      nb_dom_; // per domain: flowing pipes, the other side
  std::vector<double> p_, p_next_, p_begin_, V_, V_prev_, dV_, floor_dom_, drained_dom_;
  std::vector<double> area_;  // polygon area per domain (= V_ with VolumeReading::Polygon)
  std::vector<double> limit_; // stable fluid step per domain, s (inf: no flow or held)
  std::vector<std::uint8_t> held_;
  bool any_held_ = false;
  std::int32_t bore_ = -1;

  // Per particle: its pipes with a domain on at least one side (force gather), its last fluid
  // force.
  std::vector<std::uint32_t> pp_first_, pp_pipe_;
  std::vector<Vec3> force_;

  // Crack -> pipe: particle index by id.
  std::vector<std::int64_t> sorted_ids_;
  std::vector<std::uint32_t> sorted_index_;
  bool dense_ids_ = true;
  std::size_t cracks_seen_ = 0;
  std::uint64_t rebuilds_seen_ = ~std::uint64_t(0);

  std::vector<double> block_; // block reductions (fixed order)
  FluidBalance bal_;
  SubstepStats sub_;
  std::vector<BreakageEvent> events_;
  double peak_ = 0, peak_time_ = 0, work_ = 0;
  mutable std::vector<double> row_, hsum_; // grain_stiffness scratch (rebuilds only)
  double dt_before_ = 0;
  friend class Simulation; // start_fluid records dt_before_
};

} // namespace rl
