// The triaxial lab (ch. I Sect. 4.2): a bonded cylinder between two rigid platens (rectangle
// walls) moved symmetrically at a constant axial strain rate, confined laterally by the engine's
// cylinder wall servoing its radius to sigma_3 (our "membrane": the simplest robust choice, see
// docs/TRIAXIAL.md). Stresses come from the wall reactions over the current areas, strains from
// the wall positions; compression positive. Paths: conventional compression at constant sigma_3
// and uniaxial compression (no lateral wall; lateral strain from the outer grains). Cuboid
// specimens (six rectangle walls, three independent principal stresses: the true triaxial test of
// ch. I Sect. 5.3, Fig. 18) run in lab/cube_triaxial.hpp; run_triaxial picks by the shape.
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

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rl {

class Simulation;

// Compression: constant sigma_3, platens in. Uniaxial: no lateral wall. LateralExtension and
// AxialExtension (ch. I Sect. 5.2): from a hydrostatic state sigma_3 = p0, platens in (out) while
// the lateral target follows sigma_3 = (3 p0 - sigma_1) / 2, so that 2 d sigma_3 + d sigma_1 = 0.
// TrueTriaxial (cuboid specimens only, Sect. 5.3): sigma_3 on the x walls, sigma_2 on the y walls.
enum class TriaxialPath { Compression, Uniaxial, LateralExtension, AxialExtension, TrueTriaxial };

namespace triaxial_lab {
class LoadingObserver;
}

struct TriaxialSpec {
  TriaxialPath path = TriaxialPath::Compression;
  double sigma3 = 5e6;                   // Pa, confining stress (compression path)
  double sigma2 = 0;                     // Pa, true triaxial: intermediate stress (0: = sigma3)
  std::uint64_t ramp_steps = 0;          // true triaxial: steps of the sigma2 ramp (0: automatic)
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
  std::uint64_t record_every = 50;  // steps between records (E, nu, V_n, peak tracking)
  std::uint64_t snapshot_every = 0; // steps between particle snapshots (0: none) for pictures
  int threads = 0;
  // Called by both runs (cylinder and cube) on the scene triaxial_scene built, before the
  // Simulation is made from it: a lab changes the specimen there (e.g. apply_bedding,
  // lab/bedding.hpp). What it returns (unless null) goes in the summary as "prepared_scene".
  std::function<nlohmann::json(Scene&)> prepare_scene;
  // Watches the loading beside its probe (the anisotropy lab keeps the positions at the peak for
  // F_coe, Eq. II.11). None by default; one observer serves one test.
  std::shared_ptr<triaxial_lab::LoadingObserver> observer;
};

// One record of the loading. Cylinder: eps_l radial, sigma2 = sigma3, eps_2 = eps_l. Cuboid:
// eps_l = eps_3 (x walls, sigma_3), eps_2 and sigma2 from the y walls.
struct TriaxialRecord {
  double eps_a, eps_l, eps_v, sigma1, sigma3, q;
  std::size_t tensile, shear;
  double unbalanced;
  double sigma2 = 0, eps_2 = 0;
};

namespace triaxial_lab {
// A loading stage as a probe that keeps its records (the cylinder's and the cube's).
class LoadingProbe : public Probe {
public:
  virtual const std::vector<TriaxialRecord>& records() const = 0;
};

// Runs beside a loading probe, called as a probe after it every step (history columns, results
// in summary.json "results" under its name); `attach` hands it the loading before the first step.
class LoadingObserver : public Probe {
public:
  virtual void attach(const LoadingProbe& loading) = 0;
};

// Peak of the deviator in the loading direction and the post-peak stop (both loadings): stop
// once q < stop_fraction x peak at least post_peak_strain past the peak, or at max_strain.
struct PeakStop {
  double q = -1e300, eps = 0; // peak (signed in the loading direction) and its strain
  std::size_t index = 0;      // record of the peak
  bool stop = false;
  // A constant-mean-stress path ran out before failure: the lateral target reached zero
  // (lateral extension, sigma_1 = 3 p0) or the platens unloaded (axial extension, sigma_1 ~ 0).
  // Walls cannot pull, so the path cannot go on; the "peak" is then the path's end, not a
  // strength, and the run stops saying so (summary `path_limit_reached`).
  bool path_limit = false;
  void check_path_limit(TriaxialPath path, double sigma1, double p0);
  // d, e: deviator and axial strain times the loading direction, of record `k`.
  void update(double d, double e, std::size_t k, const TriaxialSpec& spec);
};
} // namespace triaxial_lab

// The loading stage as a probe: moves the platens, keeps the wall areas current, records, and
// stops after the peak. It holds the simulation it controls (the lab owns both).
class TriaxialLoading : public triaxial_lab::LoadingProbe {
public:
  TriaxialLoading(Simulation& sim, const TriaxialSpec& spec, SpecimenShape shape);
  std::string name() const override { return "triaxial"; }
  void on_start(const Simulation&) override;
  void on_step(const Simulation&) override;
  bool wants_stop() const override { return peak_.stop; }
  void columns(std::vector<std::string>& c) const override;
  void values(const Simulation&, std::vector<double>& v) const override;
  nlohmann::json results(const Simulation&) const override;

  const std::vector<TriaxialRecord>& records() const override { return rec_; }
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
  triaxial_lab::PeakStop peak_;
};

// Builds the bonded scene of a test from a specimen (bonds added stress-free).
Scene triaxial_scene(const Specimen& s, const TriaxialSpec& spec);

// triaxial_scene, then spec.prepare_scene on it (if set; its result in `prepared`): the scene
// both runs simulate.
Scene prepared_triaxial_scene(const Specimen& s, const TriaxialSpec& spec,
                              nlohmann::json& prepared);

// Servos all walls to sigma_3 until the stresses are within tolerance (compression path);
// returns the steps taken. Throws SceneError if it does not converge.
std::uint64_t consolidate(Simulation& sim, const TriaxialSpec& spec, SpecimenShape shape);

struct TriaxialOutcome {
  nlohmann::json summary; // the probe's results plus run facts
  std::vector<TriaxialRecord> records;
};

// Helpers shared by the cylinder and the cube loadings (triaxial.cpp, cube_triaxial.cpp).
namespace triaxial_lab {
double min_radius(const Simulation& sim);
// Least-squares slope of y over x (0 if degenerate).
double slope(const std::vector<double>& x, const std::vector<double>& y);
// Servos wall `w` to `target` (Pa) with the lab's gain and speed limit.
void servo_to(Wall& w, double target, const Simulation& sim);
// The largest relative error of the walls' stresses against `target`.
double servo_error(const std::vector<Wall>& walls, double target);
// Cracks since crack index `from`, by mode.
void count_cracks(const Simulation& sim, std::size_t from, std::size_t& tensile,
                  std::size_t& shear);
// The summary keys common to both loadings: peak, residual, cracks, Eq. 8 breakage rate, mean
// stress drift (p = (sigma1 + sigma2 + sigma3) / 3 against p0), loading facts.
void common_results(nlohmann::json& j, const Simulation& sim, const TriaxialSpec& spec,
                    const std::vector<TriaxialRecord>& rec, const PeakStop& peak, double dir,
                    std::size_t bonds0, double v_platen, double h0, std::uint64_t steps, double p0);
// Runs a loading probe until it stops (with out_dir: through rl::run, writing history.csv,
// cracks.csv and summary.json; without: in memory). `setup_steps` goes in the summary
// (consolidation_steps); t0 is the start of the whole test.
// `prepared`: what spec.prepare_scene returned (summary "prepared_scene" unless null).
TriaxialOutcome drive_loading(Simulation& sim, std::unique_ptr<LoadingProbe> loading,
                              const TriaxialSpec& spec, const std::string& out_dir,
                              std::uint64_t setup_steps, std::chrono::steady_clock::time_point t0,
                              const nlohmann::json& prepared = nullptr);
} // namespace triaxial_lab

// A whole test (a cuboid specimen runs run_cube_triaxial). With out_dir, history.csv, cracks.csv
// and summary.json go there (rl::run); without, it runs silently in memory (tests).
TriaxialOutcome run_triaxial(const Specimen& s, const TriaxialSpec& spec,
                             const std::string& out_dir = "");

} // namespace rl
