// The anisotropy lab's sweep (thesis ch. II Sects. 4.3, 6): one bedded cuboid specimen per bedding
// angle theta (one isotropic packing, bedded by apply_bedding at each theta), each tested in the
// cube lab: conventional triaxial (sigma_2 = sigma_3) at every confinement, true triaxial at one
// sigma_3 and several sigma_2. Tests run in parallel (one thread each), one directory per test,
// resumable (a test whose summary.json says done, for the same lab parameters, is read back
// instead of run). Per series (one sigma_3, or one sigma_2): q(theta), K1, K2, theta_min, E(theta)
// against Saint-Venant, cracks by class. docs/ANISOTROPY.md.
#pragma once

#include "lab/anisotropy.hpp"
#include "lab/bedding.hpp"
#include "lab/specimen.hpp"
#include "lab/triaxial.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace rl {

// Direction of sigma_2 (the cube's y walls) relative to the bedding in the true triaxial tests:
// along the strike (the bedding normal in the x-z plane: n = (sin theta, 0, cos theta)), or along
// the dip direction (the specimen of every test of the sweep is turned a quarter about z before
// bedding, so n lies in the y-z plane). The thesis does not say; the strike is the spec's
// recommended reading (§7).
enum class Sigma2Axis { Strike, Dip };

// A through-going plane of smooth joints (apply_joint_plane) added after the bedding patches:
// Jaeger's plane of weakness, a fault. Its normal is the sweep's bedding normal n_theta unless
// given; it passes through the specimen's centre unless a point is given.
struct AnisotropyPlane {
  bool fixed_normal = false;
  Vec3 normal{0, 0, 1};
  bool fixed_point = false;
  Vec3 point;
};

struct AnisotropyLabSpec {
  // The cube test: test.model / test.bond are the matrix bond (k_n0, phi_t0, ... before f),
  // the loading keys (rate, damping, stop) apply to every test; path, sigma3, sigma2 are set
  // per test.
  TriaxialSpec test;
  // Joints, f(phi, theta), R(theta), seeds; theta_deg is set per test.
  BeddingSpec bedding;
  std::vector<double> thetas{0, 15, 30, 45, 60, 75, 90};           // degrees
  std::vector<double> confinements{1e6, 5e6, 20e6, 40e6, 50e6};    // Pa, sigma_2 = sigma_3
  double true_sigma3 = 20e6;                                       // Pa
  std::vector<double> sigma2_values{20e6, 25e6, 30e6, 35e6, 40e6}; // Pa (empty: none)
  Sigma2Axis sigma2_axis = Sigma2Axis::Strike;
  bool patches = true;                 // the bedding patches (apply_bedding); false: planes only
  std::vector<AnisotropyPlane> planes; // through-going joint planes, with bedding.joint
  bool f_coe = true;                   // F_coe files per test (fcoe.vtu, fcoe_pairs.vtp)
  bool snapshots = true; // particle snapshots at the start and the end of each loading
};

// Refuses a lab spec before any work (SceneError naming the field): thetas outside 0-90,
// confinements <= 0, sigma_2 < sigma_3, the bedding (check_bedding_spec).
void check_anisotropy_spec(const AnisotropyLabSpec& spec);

// The lab's parameters as JSON (summary, and the fingerprint that decides what resuming reuses).
nlohmann::json anisotropy_spec_json(const AnisotropyLabSpec& spec);

struct AnisotropyTest {
  double theta_deg = 0, sigma3 = 0, sigma2 = 0; // sigma2 == sigma3: conventional triaxial
  bool conventional() const { return sigma2 == sigma3; }
  std::string name() const; // "theta45_s3_20" or "theta45_s3_20_s2_30" (MPa)
};

// The tests of a sweep: every theta at every confinement, then every theta at true_sigma3 with
// each sigma_2 > true_sigma3 (sigma_2 = sigma_3 is the conventional test, run once).
std::vector<AnisotropyTest> anisotropy_tests(const AnisotropyLabSpec& spec);

struct AnisotropyTestResult {
  AnisotropyTest test;
  std::string dir;                // relative to the sweep directory
  std::string status = "pending"; // done | failed
  std::string error;
  bool resumed = false; // read back from an earlier run
  double peak_q = 0, residual_q = 0, young_modulus = 0, poisson_ratio = 0, peak_axial_strain = 0;
  bool reached_post_peak = false;
  CrackClasses cracks;    // of the loading
  std::size_t joints = 0; // smooth joints of the bedded specimen (patches and planes)
  std::size_t bonds = 0;  // all bonds
  std::size_t bonds_intact_start = 0, bonds_intact_end = 0; // over the loading
  bool cracks_equal_intact_loss = false;                    // per family
  nlohmann::json f_coe;                                     // DisplacementJumps::to_json + interval
  nlohmann::json bedding;                                   // BeddingReport::to_json
  double wall_seconds = 0, cpu_seconds = 0;
  std::uint64_t steps = 0;
  nlohmann::json to_json() const;
  static AnisotropyTestResult from_json(const nlohmann::json& j);
};

// One test on the (isotropic, bonded) specimen: bedding at test.theta_deg, cube test. With
// `dir` the run writes its files there (history.csv, cracks.csv, summary.json with an
// "anisotropy_test" block, snapshots, fcoe.*); without, it runs in memory (tests).
AnisotropyTestResult run_anisotropy_test(const Specimen& specimen, const AnisotropyLabSpec& spec,
                                         const AnisotropyTest& test, const std::string& dir = "");

// A series at one (sigma_3, sigma_2): the tests over theta and what they give.
struct AnisotropySeries {
  double sigma3 = 0, sigma2 = 0;
  std::vector<double> theta, peak_q, residual_q, young_modulus;
  StrengthAnisotropy strength; // K1, K2, theta_min (Eqs. II.9-II.10)
  // E at 45 degrees against the Saint-Venant estimate from E(0) and E(90) (0 when missing).
  double young_45 = 0, young_45_saint_venant = 0;
  CrackClasses cracks; // summed over theta
  nlohmann::json to_json() const;
};

struct AnisotropySweep {
  std::vector<AnisotropyTestResult> tests;
  std::vector<AnisotropySeries> conventional;  // one per confinement (sigma_2 = sigma_3)
  std::vector<AnisotropySeries> true_triaxial; // one per sigma_2 at true_sigma3 (incl. = sigma_3)
  nlohmann::json to_json() const;
};

// The series of a set of results (complete or not: the tests that are done).
AnisotropySweep summarise_anisotropy(const AnisotropyLabSpec& spec,
                                     std::vector<AnisotropyTestResult> tests);

struct AnisotropySweepOptions {
  std::string out_dir; // one directory per test below it (tests/<name>/)
  int jobs = 1;        // tests at once (each on one thread when > 1)
  bool resume = true;  // reuse tests whose summary.json says done for the same parameters
  // Called (from the thread that ran it, one call at a time) as each test ends.
  std::function<void(const AnisotropyTestResult&, std::size_t done, std::size_t total)> on_test;
};

// Runs (or resumes) every test of the spec on the specimen. A failed test is recorded with its
// error and does not stop the others.
AnisotropySweep run_anisotropy_sweep(const Specimen& specimen, const AnisotropyLabSpec& spec,
                                     const AnisotropySweepOptions& options);

// The specimen turned a quarter about its vertical axis (x -> y, y -> -x about its centre):
// Sigma2Axis::Dip tests bed it instead of the original.
Specimen quarter_turned(const Specimen& s);

} // namespace rl
