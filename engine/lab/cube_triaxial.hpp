// The cube (true triaxial) test of ch. I Sect. 5.3, Fig. 18: a cuboid bonded specimen between six
// servo-controlled rectangle walls with three independent principal stresses. The x pair servos
// to sigma_3 (minor), the y pair to sigma_2 (intermediate), the z pair (platens) moves
// symmetrically at the axial strain rate (sigma_1, major). Compression positive, SI units.
//
// A run: hydrostatic consolidation to sigma_3 (consolidate, as the cylinder) -> the y walls and
// the platens raise their stress together from sigma_3 to sigma_2 along a servo ramp, the x walls
// holding sigma_3, so that sigma_1 >= sigma_2 >= sigma_3 throughout -> axial loading until the
// post-peak stop of the cylinder (TriaxialSpec stop_fraction, post_peak_strain, max_strain).
// Stresses are the wall reactions over the current areas (refreshed every step), strains come
// from the wall positions relative to the start of the axial loading: eps_1 (z), eps_2 (y),
// eps_3 (x), eps_v = eps_1 + eps_2 + eps_3. The constant-mean-stress extension paths of
// Sect. 5.2 run on the cube too (both lateral pairs follow (3 p0 - sigma_1) / 2).
#pragma once

#include "lab/triaxial.hpp"

namespace rl {

// Intermediate principal stress of a spec: sigma2 of the true triaxial path (0: sigma3), else
// the lateral stress sigma3.
double intermediate_stress(const TriaxialSpec& spec);

// Lode angle from the principal stresses (compression positive, any order), from the deviatoric
// invariants: sin 3 theta = (3 sqrt(3) / 2) J3 / J2^(3/2), theta in [-pi/6, pi/6]. The thesis'
// convention (Sect. 5.2): theta = +pi/6 when sigma_1 > sigma_2 = sigma_3 (conventional
// compression, lateral extension), -pi/6 when sigma_1 = sigma_2 > sigma_3 (axial extension). For
// sigma_1 >= sigma_2 >= sigma_3 it equals atan((1 - 2 b) / sqrt(3)), b = (s2 - s3) / (s1 - s3).
// 0 for a hydrostatic state.
double lode_angle(double sigma1, double sigma2, double sigma3);

// From the hydrostatic sigma_3 state: the x walls hold sigma_3 while the y walls and the platens
// raise their target from sigma_3 to sigma_2 over `ramp_steps` (0: automatic, a stress increment
// per step of E_c x the axial strain per step, E_c = k_n / (4 R) from Eq. 6), then hold until
// every wall is within consolidation_tolerance of its target and the unbalanced-force ratio is
// below 0.05. Returns the steps taken (0 if sigma_2 = sigma_3); throws SceneError if it does not
// settle within max_consolidation_steps after the ramp.
std::uint64_t raise_intermediate_stress(Simulation& sim, const TriaxialSpec& spec);

// The axial loading of the cube as a probe (history.csv columns, cracks.csv through rl::run).
class CubeTriaxialLoading : public triaxial_lab::LoadingProbe {
public:
  CubeTriaxialLoading(Simulation& sim, const TriaxialSpec& spec);
  std::string name() const override { return "triaxial"; }
  void on_start(const Simulation&) override;
  void on_step(const Simulation&) override;
  bool wants_stop() const override { return peak_.stop; }
  void columns(std::vector<std::string>& c) const override;
  void values(const Simulation&, std::vector<double>& v) const override;
  nlohmann::json results(const Simulation&) const override;

  const std::vector<TriaxialRecord>& records() const override { return rec_; }
  TriaxialRecord measure() const;
  // Facts of the stages before the loading, reported in the results.
  void set_setup(std::uint64_t consolidation_steps, std::size_t consolidation_cracks,
                 std::uint64_t ramp_steps, std::size_t ramp_cracks) {
    cons_steps_ = consolidation_steps, cons_cracks_ = consolidation_cracks;
    ramp_steps_ = ramp_steps, ramp_cracks_ = ramp_cracks;
  }

private:
  // Servo targets of the x (sigma_3) and y (sigma_2) walls now.
  double target_x() const;
  double target_y() const;

  Simulation& sim_;
  TriaxialSpec spec_;
  double h0_ = 0, lx0_ = 0, ly0_ = 0, v_platen_ = 0;
  double dir_ = 1; // +1: the platens close, -1: they open (axial extension)
  std::size_t bonds0_ = 0, cracks0_ = 0;
  std::uint64_t steps_ = 0, cons_steps_ = 0, ramp_steps_ = 0;
  std::size_t cons_cracks_ = 0, ramp_cracks_ = 0;
  std::vector<TriaxialRecord> rec_;
  triaxial_lab::PeakStop peak_;
  // Per record: the largest relative error of one lateral wall against its target.
  std::vector<double> servo_dev_;
};

// A whole cube test (run_triaxial calls it for cuboid specimens); outputs as run_triaxial.
TriaxialOutcome run_cube_triaxial(const Specimen& s, const TriaxialSpec& spec,
                                  const std::string& out_dir = "");

} // namespace rl
