// Hydraulic fracturing scenario files (TOML, thesis ch. III) -> a 2D disc specimen (generated or
// loaded, with its borehole), the bond, and one of three tests: uniaxial compression or direct
// tension (the calibration of Sect. 3.1) or injection (Sects. 3.2-4), optionally over a series
// (confinement, viscosity, rate). Every key is checked (file:line: what was expected) before any
// work: unknown keys, wrong types, negative viscosity/rate/bulk modulus, e_res > e_ini, a bore
// outside the specimen, fluid asked of a 3D specimen. docs/HYDROFRAC.md lists the keys.
#pragma once

#include "lab/disc_lab.hpp"
#include "lab/injection.hpp"
#include "lab/specimen.hpp"
#include "scenario/scenario.hpp"

#include <map>
#include <string>
#include <vector>

namespace rl {

enum class HydrofracTest { Uniaxial, Tension, Injection };

struct HydrofracScenario {
  std::string path, title;
  HydrofracTest test = HydrofracTest::Injection;
  SpecimenSpec specimen;            // 2D: shape Rectangle, count from width x height
  double width = 0.3, height = 0.3; // m, the target size the count is estimated for
  double porosity_estimate = 0.16;  // for that count (the compaction decides the final one)
  std::string specimen_file, save_file;
  bool rebond = false;
  Vec3 bore_centre;            // m, about the specimen's centre
  double bore_diameter = 0;    // m (injection; lined with discs of r_min)
  double lining_radius = 1e-3; // m (= r_min)
  DiscTestSpec disc;           // uniaxial, tension
  InjectionSpec injection;     // injection
  // [series]: one key of sigma1, sigma3, viscosity, rate and its values (one run each).
  std::string series_key;
  std::vector<double> series_values;
  // Line of each key that maps to a FluidSpec field (FluidSpecError::field -> file:line).
  std::map<std::string, int> fluid_lines;
};

HydrofracScenario load_hydrofrac_scenario(const std::string& path);
HydrofracScenario parse_hydrofrac_scenario(const std::string& text, const std::string& file);

// The specimen: loaded from specimen_file if it exists, else generated (and saved to save_file
// if given); an injection scenario's specimen gets its borehole (a loaded one must have it).
Specimen hydrofrac_specimen(const HydrofracScenario& s);

// The scenario with point k of its series applied (the key's value set on the test).
HydrofracScenario series_point(const HydrofracScenario& s, std::size_t k);
// "sigma3_15MPa", "viscosity_0.0003Pas", "rate_5e-05m3s": a run directory name for a point.
std::string series_point_name(const std::string& key, double value);

} // namespace rl
