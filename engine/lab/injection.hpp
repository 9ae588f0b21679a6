// The hydraulic fracturing lab (thesis ch. III Sects. 3.2-4, Figs. III.5-III.14): a 2D bonded
// disc specimen with a central borehole lined with R_min discs, four servo walls (sigma_1 on the
// x walls, sigma_3 on the y walls), consolidation, then fluid injected into the bore at a rate Q
// through the fluid network (engine/fluid) until the stop rule.
//
// A run: scene from the specimen (bonds stress-free) -> biaxial consolidation (the x walls servo
// to sigma_1, the y walls to sigma_3, until within tolerance and the unbalanced ratio < 0.05)
// -> the fluid network is built from the contacts then (bore domain, impermeable outer band of
// `jacket_width`, the "rubber jacket" of Fig. III.6) -> injection while the walls keep servoing.
//
// What the InjectionProbe reads (summary.json "injection", docs/HYDROFRAC.md):
//  * breakdown pressure p_b = the largest bore pressure, and its time;
//  * the stages of the bore-pressure curve (Fig. III.7b): alpha1, the first crack at the bore
//    (a bond of a lining disc, or within 3 mean diameters of the bore wall) and the pressure
//    then; alpha2, the breakdown peak; the drop (first time below 90 % of p_b after the peak, and
//    the lowest pressure before the end); alpha3-alpha4, the propagation (the pressure's range
//    and its local peaks after the drop) to the end;
//  * the stop rule (spec §6): a crack reaches the impermeable band after the breakdown, or the
//    bore pressure stays below `drop_fraction` x p_b for `drop_hold` after the breakdown, or
//    `max_time` of injection;
//  * cracks by mode (during consolidation and injection), the main fracture's orientation (the
//    major axis of the crack-segment orientation tensor of the injection's cracks, in degrees
//    from x = sigma_1) and of the crack points about the bore, and the number of fracture wings
//    (angular clusters of cracks around the bore);
//  * p_b beside Eq. III.13 (Kirsch / Hubbert-Willis): p_b = sigma_t - sigma_1 + 3 sigma_3 - p0.
#pragma once

#include "fluid/fluid_spec.hpp"
#include "lab/probe.hpp"
#include "lab/specimen.hpp"
#include "lab/triaxial.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rl {

struct InjectionSpec {
  // Bond model and parameters, grain friction, density, mass scale, local damping, time-step
  // safety, consolidation tolerance and steps, threads (path, sigma3, strain rate: not used).
  TriaxialSpec lab;
  double sigma1 = 20e6; // Pa, the x walls (compression positive)
  double sigma3 = 20e6; // Pa, the y walls
  // Viscosity, bulk modulus, aperture law, rate, exchange and sub-step readings; the bore and
  // the impermeable band are filled in by the lab from the specimen and jacket_width.
  FluidSpec fluid;
  double jacket_width = 5e-3; // m: particles whose centre lies this close to the edge are sealed
  // Eq. III.13: sigma_t (the calibrated direct tension, Table III.1's simulation gives 20.3 MPa);
  // p0 is fluid.initial_pressure.
  double tensile_strength = 20.3e6;
  // Stop rule. The drop after a peak is looked for only once the bore pressure has passed
  // `breakdown_floor` (0: sigma_3, the pressure a fracture needs to open against the minor stress):
  // below it, the bore's pressure follows the grains' residual motion (its volume breathes by
  // ~1e-8 m^3 per few steps, what 1e-5 m^3/s injects in ~1e-3 s) and its first maximum is noise.
  double breakdown_floor = 0;
  double drop_fraction = 0.5; // stop once the bore pressure stays below this x p_b ...
  double drop_hold = 0;       // ... for this long, s (0: a tenth of the time to breakdown)
  bool stop_at_band = true;   // stop when a crack reaches the impermeable band after breakdown
  double max_time = 0; // s of injection (0: 4 x the time the bore needs to reach III.13's p_b
                       // with no leak-off, K_f Q / V_bore, and at least 0.05 s)
  double record_interval = 0;   // s between history rows (0: 400 rows over max_time)
  double snapshot_interval = 0; // s between snapshots (particles + fluid), 0: none
};

// The stages of the bore-pressure curve and the stop (times from the injection start, s).
struct InjectionStages {
  double alpha1_time = -1, alpha1_pressure = 0; // first crack at the bore
  double peak_time = 0, peak_pressure = 0;      // alpha2: breakdown
  double drop_time = -1, drop_pressure = 0;     // first below 90 % of p_b after the peak
  double min_after_peak = 0;                    // lowest bore pressure after the peak
  double band_time = -1;                        // a crack reached the impermeable band
  double below_since = -1;                      // the bore pressure below drop_fraction p_b since
  std::size_t local_peaks_after_drop = 0;       // the propagation's oscillations (alpha3-alpha4)
  double end_time = 0, end_pressure = 0;
  std::string stop_reason;
};

class InjectionProbe : public Probe {
public:
  InjectionProbe(const InjectionSpec& spec, const Specimen& s, std::uint64_t consolidation_steps,
                 std::size_t consolidation_cracks);
  std::string name() const override { return "injection"; }
  void on_start(const Simulation&) override;
  void on_step(const Simulation&) override;
  bool wants_stop() const override { return stop_; }
  void columns(std::vector<std::string>& c) const override;
  void values(const Simulation&, std::vector<double>& v) const override;
  nlohmann::json results(const Simulation&) const override;
  const InjectionStages& stages() const { return st_; }

private:
  void scan_new_cracks(const Simulation& sim, double t);
  InjectionSpec spec_;
  Vec3 bore_c_;
  double bore_r_ = 0, lining_r_ = 0, mean_r_ = 0;
  std::uint64_t consolidation_steps_ = 0;
  std::size_t consolidation_cracks_ = 0, cracks0_ = 0, scanned_ = 0, bonds0_ = 0;
  double t0_ = 0, hold_ = 0;
  std::vector<std::uint8_t> band_, lining_; // per particle
  InjectionStages st_;
  // Local peaks of the smoothed bore pressure after the drop (a rise of 2 % of p_b, then a fall).
  double trend_ref_ = 0;
  int trend_ = 0;
  bool stop_ = false;
};

// The x walls servo to sigma1, the y walls to sigma3 (the triaxial lab's gains and speed limit).
void servo_biaxial(Simulation& sim, const InjectionSpec& spec);

// Servo: the x walls to sigma1, the y walls to sigma3 (the triaxial lab's gains), until every
// wall is within the tolerance and the unbalanced ratio < 0.05; returns the steps. Throws
// SceneError if it does not converge in lab.max_consolidation_steps.
std::uint64_t consolidate_biaxial(Simulation& sim, const InjectionSpec& spec);

// Time of injection the stop rule allows when max_time = 0 (see InjectionSpec::max_time), for a
// bore of apparent volume v_bore (m^3 per metre).
double default_injection_time(const InjectionSpec& spec, double v_bore);

// Eq. III.13.
inline double kirsch_breakdown(double sigma_t, double sigma1, double sigma3, double p0) {
  return sigma_t - sigma1 + 3 * sigma3 - p0;
}

struct InjectionOutcome {
  nlohmann::json summary;
  InjectionStages stages;
};

// A whole test on a specimen with a borehole. With out_dir: history.csv, cracks.csv,
// snapshots (particles + fluid) and summary.json there (rl::run); without: in memory.
InjectionOutcome run_injection(const Specimen& s, const InjectionSpec& spec,
                               const std::string& out_dir = "");

} // namespace rl
