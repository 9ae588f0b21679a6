// The anisotropic rock lab (thesis ch. II, Tournemire shale): what a theta x sigma_3 (x sigma_2)
// sweep of bedded cuboid specimens measures, above the cube lab (lab/cube_triaxial.hpp) and the
// bedding insertion (lab/bedding.hpp).
//
// - cracks in the four classes of Sect. 5.1 (tensile/shear x smooth joint/matrix);
// - the strength anisotropy of a series q(theta): K1 = q(90)/q(0) (Eq. II.9), K2 = q_max/q_min
//   (Eq. II.10) and the weakest bedding angle;
// - the localisation coefficient F_coe (Eq. II.11): per bonded pair, the jump |u_j - u_i| of the
//   displacement over a post-peak interval (from the peak to the end of the test), normalised by
//   its specimen maximum, also by its 99th percentile (one loose grain sets the maximum);
// - the Saint-Venant estimate of E(theta) from E(0) and E(90) (spec §6.4).
//
// Compression positive, SI units, theta in degrees (the bedding dip from the x-y plane, load
// along z: 0 loads across the layers, 90 along them). docs/ANISOTROPY.md.
#pragma once

#include "bond/bond.hpp"
#include "core/vec3.hpp"
#include "lab/triaxial.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace rl {

class Simulation;

// Cracks by class (ch. II Sect. 5.1, Figs. II.13-II.14).
struct CrackClasses {
  std::size_t tensile_joint = 0, shear_joint = 0, tensile_matrix = 0, shear_matrix = 0;
  std::size_t joint() const { return tensile_joint + shear_joint; }
  std::size_t matrix() const { return tensile_matrix + shear_matrix; }
  std::size_t tensile() const { return tensile_joint + tensile_matrix; }
  std::size_t shear() const { return shear_joint + shear_matrix; }
  std::size_t total() const { return joint() + matrix(); }
  double joint_share() const { return total() ? double(joint()) / double(total()) : 0; }
  double tensile_share() const { return total() ? double(tensile()) / double(total()) : 0; }
  nlohmann::json to_json() const;
};

// The cracks of `cracks` from index `from` on, by class.
CrackClasses classify_cracks(const std::vector<Crack>& cracks, std::size_t from = 0);

// Eqs. II.9-II.10 over one series of peak deviators q(theta) (same length, theta ascending).
struct StrengthAnisotropy {
  double k1 = 0; // q(90) / q(0), Eq. II.9 (0 when the series lacks 0 or 90 degrees)
  double k2 = 0; // q_max / q_min, Eq. II.10
  double q_max = 0, q_min = 0;
  double theta_max = 0, theta_min = 0; // degrees, on the grid
  // The minimum of the parabola through the grid minimum and its two neighbours (degrees);
  // the grid value when the minimum is at an end of the series.
  double theta_min_fit = 0;
  nlohmann::json to_json() const;
};
StrengthAnisotropy strength_anisotropy(const std::vector<double>& theta_deg,
                                       const std::vector<double>& q);

// Saint-Venant's estimate of a transversely isotropic modulus at bedding angle theta:
// 1 / E(theta) = cos^2(theta) / E(0) + sin^2(theta) / E(90) (spec §6.4).
double saint_venant_modulus(double e0, double e90, double theta_deg);

// Eq. II.11 per bonded pair: the jump of the displacement between its two particles over an
// interval, |(x_j - x_i)(end) - (x_j - x_i)(start)|, for every bond of the test (intact or not).
struct DisplacementJumps {
  std::vector<std::uint32_t> i, j;
  std::vector<BondFamily> family;
  std::vector<std::uint8_t> intact; // at the end of the interval
  std::vector<double> jump;         // m
  double max = 0, p99 = 0, median = 0, mean = 0;
  std::size_t size() const { return jump.size(); }
  // F_coe = jump / max (Eq. II.11) and the robust variant min(1, jump / p99).
  double f_coe(std::size_t k) const { return max > 0 ? jump[k] / max : 0; }
  double f_coe_p99(std::size_t k) const { return p99 > 0 ? std::min(1.0, jump[k] / p99) : 0; }
  // Per particle: the largest F_coe (or F_coe over p99) of its pairs; 0 for unbonded ones.
  std::vector<double> particle_max(std::size_t particles, bool over_p99) const;
  // Mean jump of the joint pairs over the mean jump of the matrix pairs (localisation along the
  // bedding), 0 when either family is empty.
  double joint_to_matrix() const;
  nlohmann::json to_json() const;
};
DisplacementJumps displacement_jumps(const BondList& bonds, const std::vector<Vec3>& from,
                                     const std::vector<Vec3>& to);

// Watches a loading of a bedded specimen (the spec's observer, triaxial.hpp): counts the
// loading's cracks by class and the intact bonds by family at its start and end, and keeps the
// particle positions at the running peak of q, so that at the end it holds the displacement
// jumps from the peak to the end of the test (F_coe). With an output directory it writes
// fcoe.vtu and fcoe_pairs.vtp there (docs/OUTPUTS.md, "Anisotropy lab"). Its results
// (summary.json "results"."anisotropy"): the crack classes, the bookkeeping check and the
// statistics of the jumps.
class AnisotropyObserver : public triaxial_lab::LoadingObserver {
public:
  explicit AnisotropyObserver(std::string out_dir = "", bool f_coe = true)
      : out_dir_(std::move(out_dir)), f_coe_(f_coe) {}
  std::string name() const override { return "anisotropy"; }
  void attach(const triaxial_lab::LoadingProbe& loading) override { loading_ = &loading; }
  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim) override;
  nlohmann::json results(const Simulation& sim) const override;

  // After results(): the loading's cracks by class, the intact bonds by family at its start and
  // end, and the jumps of the post-peak interval.
  const CrackClasses& cracks() const { return classes_; }
  std::size_t joints_intact_start() const { return joints0_; }
  std::size_t matrix_intact_start() const { return matrix0_; }
  std::size_t joints_intact_end() const { return joints1_; }
  std::size_t matrix_intact_end() const { return matrix1_; }
  const DisplacementJumps& jumps() const { return jumps_; }

private:
  void finish(const Simulation& sim) const;
  void write_files(const Simulation& sim) const;
  std::string out_dir_;
  bool f_coe_ = true;
  const triaxial_lab::LoadingProbe* loading_ = nullptr;
  std::size_t seen_records_ = 0, cracks0_ = 0, joints0_ = 0, matrix0_ = 0;
  double best_q_ = -1e300, peak_eps_ = 0;
  std::vector<Vec3> start_pos_, peak_pos_;
  mutable CrackClasses classes_;
  mutable std::size_t joints1_ = 0, matrix1_ = 0;
  mutable DisplacementJumps jumps_;
  mutable bool done_ = false;
};

} // namespace rl
