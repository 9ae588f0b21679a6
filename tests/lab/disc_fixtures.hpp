// Shared 2D specimens of the ch. III lab tests (discs of unit thickness, R = 1-1.66 mm as the
// thesis's Table III.2), built once per test process with fixed seeds.
#pragma once

#include "bond/bond.hpp"
#include "lab/injection.hpp"
#include "lab/specimen.hpp"

#include <cmath>

namespace rl::disc_test {

// A rectangle of `w` x `h` metres of Table III.2 grains: the count that fills it at porosity
// 0.16 (what the frictionless compaction gives, docs/HYDROFRAC.md).
inline SpecimenSpec rectangle_spec(double w, double h, std::uint64_t seed) {
  SpecimenSpec s;
  s.shape = SpecimenShape::Rectangle;
  s.grades = banded_grades(1e-3, 1.66, true);
  double a = 0, f = 0;
  for (std::size_t k = 0; k < s.grades.radius.size(); ++k)
    a += M_PI * s.grades.radius[k] * s.grades.radius[k] * s.grades.fraction[k],
        f += s.grades.fraction[k];
  s.count = std::size_t(std::llround(w * h * (1 - 0.16) / (a / f)));
  s.aspect = h / w;
  s.seed = seed;
  s.threads = 1; // the test machine is shared: no OpenMP spinning
  s.max_steps = 400000;
  return s;
}

// The new bond with Table III.1's strengths and frictions, k_s/k_n = 0.67 and k_n raised to the
// 2D calibration of docs/HYDROFRAC.md (Table III.1's 7.6e8 N/m gives E ~ 1 GPa on unit-thickness
// discs).
inline BondParams ch3_bond(double kn = 2.0e10) {
  BondParams b;
  b.kn = kn;
  b.ks = 0.67 * kn;
  b.phi_nt = 6.7e4;
  b.phi_s = 2.1e5;
  b.tan_phi1 = 1.5;
  b.tan_phi2 = 0.5;
  b.phi_ncr = 4.2e5;
  b.tan_phi_r = 0.5;
  return b;
}

// The 2D calibration of docs/HYDROFRAC.md (the samples' [bond]): k_n 3.4e10 N/m, k_s/k_n 0.4,
// Table III.1's strengths x 1.31 (UCS 79 MPa, E 27 GPa, nu 0.2 on 150 x 300 mm).
inline BondParams calibrated_bond() {
  BondParams b = ch3_bond(3.4e10);
  b.ks = 0.4 * b.kn;
  b.phi_nt = 8.8e4;
  b.phi_s = 2.76e5;
  b.phi_ncr = 5.51e5;
  return b;
}
// sigma_t of that calibration (direct tension), for Eq. III.13.
inline constexpr double kTensileStrength = 19.9e6;
// Density scaling of the injection runs (docs/HYDROFRAC.md "Time scales").
inline constexpr double kMassScale = 1e5;

// 40 x 80 mm (about 480 discs): the calibration tests' reduced specimen.
inline const Specimen& small_rectangle() {
  static const Specimen s = make_specimen(rectangle_spec(0.04, 0.08, 2019));
  return s;
}

// 100 x 100 mm of Table III.2 grains with the thesis's 15 mm bore lined with R_min discs (about
// 1,460 discs): the injection tests' reduced specimen.
inline const Specimen& bored_specimen() {
  static const Specimen s = [] {
    const SpecimenSpec spec = rectangle_spec(0.1, 0.1, 2020);
    Specimen p = make_specimen(spec);
    cut_borehole(p, spec, p.centre, 7.5e-3, 1e-3);
    return p;
  }();
  return s;
}

// An injection at sigma1 (x) : sigma3 (y) with the calibrated bond and the Table III.2 fluid
// (InjectionSpec's defaults: mu 1e-3 Pa s, K_f 2 GPa, e_ini 1.5 um, e_res 0.5 um, alpha 0.15/MPa),
// Q = 1e-5 m^3/s; as the samples, Eq. III.11's sigma_n read as a force and apertures capped at
// 20 um (docs/HYDROFRAC.md "Readings", "Sub-steps").
inline InjectionSpec base_injection(double sigma1, double sigma3) {
  InjectionSpec s;
  s.lab.bond = calibrated_bond();
  s.lab.grain_friction = 0.5;
  s.lab.mass_scale = kMassScale;
  s.lab.threads = 1;
  s.sigma1 = sigma1;
  s.sigma3 = sigma3;
  s.tensile_strength = kTensileStrength;
  s.fluid.injection_rate = 1e-5;
  s.fluid.aperture.e_max = 2e-5;
  s.fluid.aperture.reading = NormalReading::Force;
  return s;
}

} // namespace rl::disc_test
