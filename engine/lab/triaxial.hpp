// The triaxial lab (ch. I Sect. 4.2): a bonded cylinder between two rigid platens (rectangle
// walls) moved symmetrically at a constant axial strain rate, confined laterally by the engine's
// cylinder wall servoing its radius to sigma_3 (our "membrane": the simplest robust choice, see
// docs/TRIAXIAL.md). Stresses come from the wall reactions over the current areas, strains from
// the wall positions; compression positive. Paths: conventional compression at constant sigma_3
// and uniaxial compression (no lateral wall; lateral strain from the outer grains).
//
// A run: build the scene from a specimen and bond it -> consolidate (all walls servo to sigma_3)
// -> load until the post-peak stop (q below a fraction of the peak, or a strain limit). The
// loading is a probe (TriaxialLoading) so that `rl::run` writes history.csv and cracks.csv.
#pragma once

#include "bond/bond.hpp"
#include "core/scene.hpp"
#include "lab/probe.hpp"
#include "lab/specimen.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace rl {

class Simulation;

// Compression: constant sigma_3, platens in. Uniaxial: no lateral wall. LateralExtension and
// AxialExtension (ch. I Sect. 5.2): from a hydrostatic state sigma_3 = p0, platens in (out) while
// the lateral target follows sigma_3 = (3 p0 - sigma_1) / 2, so that 2 d sigma_3 + d sigma_1 = 0.
enum class TriaxialPath { Compression, Uniaxial, LateralExtension, AxialExtension };

struct TriaxialSpec {
  TriaxialPath path = TriaxialPath::Compression;
  double sigma3 = 5e6;                   // Pa, confining stress (compression path)
  std::string model = "new_bond";        // bond model name (bond_registry.hpp)
  BondParams bond;                       // kn, ks of the grains and the bond parameters
  double grain_friction = 0.3;           // unbonded grain contacts (pairs that were not bonded)
  double wall_stiffness_ratio = 1;       // wall k_n = ratio x bond kn; walls are frictionless
  double density = 0;                    // kg/m^3; 0: the specimen's
  double mass_scale = 1;                 // density scaling (multiplies every mass and inertia)
  double local_damping = 0.7;            // PFC local damping
  double safety_factor = 0.3;            // of the critical time step
  double strain_per_step = 1e-6;         // axial strain per step (loading rate); the rate in 1/s
  double strain_rate = 0;                // ... or 1/s if > 0 (then strain_per_step = rate x dt)
  double stop_fraction = 0.7;            // stop once q < stop_fraction x peak after the peak
  double post_peak_strain = 2e-3;        // ... and at least this far past the peak strain
  double max_strain = 0.03;              // axial strain limit
  double consolidation_tolerance = 0.02; // relative wall-stress error to start loading
  std::uint64_t max_consolidation_steps = 30000;
  std::uint64_t record_every = 50; // steps between records (E, nu, V_n, peak tracking)
  std::uint64_t snapshot_every = 0; // steps between particle snapshots (0: none) for pictures
  int threads = 0;
};

// One record of the loading.
struct TriaxialRecord {
  double eps_a, eps_l, eps_v, sigma1, sigma3, q;
  std::size_t tensile, shear;
  double unbalanced;
};

// The loading stage as a probe: moves the platens, keeps the wall areas current, records, and
// stops after the peak. It holds the simulation it controls (the lab owns both).
class TriaxialLoading : public Probe {
public:
  TriaxialLoading(Simulation& sim, const TriaxialSpec& spec, SpecimenShape shape);
  std::string name() const override { return "triaxial"; }
  void on_start(const Simulation&) override;
  void on_step(const Simulation&) override;
  bool wants_stop() const override { return stop_; }
  void columns(std::vector<std::string>& c) const override;
  void values(const Simulation&, std::vector<double>& v) const override;
  nlohmann::json results(const Simulation&) const override;

  const std::vector<TriaxialRecord>& records() const { return rec_; }
  TriaxialRecord measure() const;

private:
  Simulation& sim_;
  TriaxialSpec spec_;
  SpecimenShape shape_;
  double h0_ = 0, r0_ = 0, v_platen_ = 0;
  double dir_ = 1; // +1: the platens close (q > 0), -1: they open (axial extension, q < 0)
  std::vector<double> rho0_; // uniaxial: initial radial distance of the outer grains (or -1)
  std::size_t bonds0_ = 0, cracks0_ = 0;
  std::uint64_t steps_ = 0;
  std::vector<TriaxialRecord> rec_;
  double peak_q_ = -1e300, peak_eps_ = 0;
  std::size_t peak_index_ = 0;
  bool stop_ = false;
};

// Builds the bonded scene of a test from a specimen (bonds added stress-free).
Scene triaxial_scene(const Specimen& s, const TriaxialSpec& spec);

// Servos all walls to sigma_3 until the stresses are within tolerance (compression path);
// returns the steps taken. Throws SceneError if it does not converge.
std::uint64_t consolidate(Simulation& sim, const TriaxialSpec& spec, SpecimenShape shape);

struct TriaxialOutcome {
  nlohmann::json summary; // the probe's results plus run facts
  std::vector<TriaxialRecord> records;
};

// A whole test. With out_dir, history.csv, cracks.csv and summary.json go there (rl::run);
// without, it runs silently in memory (tests).
TriaxialOutcome run_triaxial(const Specimen& s, const TriaxialSpec& spec,
                             const std::string& out_dir = "");

} // namespace rl
