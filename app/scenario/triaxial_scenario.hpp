// Triaxial scenario files (TOML) -> a specimen (generated or loaded), a bond model with its
// parameters and a triaxial test. Every key is checked like scenario.cpp does: unknown keys,
// wrong types and nonsensical values stop with file:line: message. docs/TRIAXIAL.md lists them.
#pragma once

#include "lab/specimen.hpp"
#include "lab/triaxial.hpp"
#include "scenario/scenario.hpp"

#include <string>
#include <vector>

namespace rl {

struct TriaxialScenario {
  std::string path, title;
  SpecimenSpec specimen;
  std::string specimen_file; // load this specimen (stem, relative to the scenario) if set...
  std::string save_file;     // ... or generate it and save it here if set
  bool rebond = false; // [specimen] sets gap_ratio or coordination: a loaded specimen is rebonded
  TriaxialSpec test;
  std::vector<double> confinements;  // sigma_3 values of an envelope (Pa)
  std::vector<double> sigma2_values; // sigma_2 values of a true triaxial sweep (Pa, cuboid)
};

TriaxialScenario load_triaxial_scenario(const std::string& path);
TriaxialScenario parse_triaxial_scenario(const std::string& text, const std::string& source_name);

// The specimen of a scenario: loaded from specimen_file if it exists, else generated (and
// saved to save_file if given). A loaded specimen keeps its bonds unless the scenario sets
// gap_ratio or coordination (then its pairs are chosen again, select_bond_pairs).
Specimen scenario_specimen(const TriaxialScenario& s);

// The readers of the triaxial scenario's tables, for the labs built on the cube lab
// (anisotropy_scenario.cpp). Table is scenario/lab_toml_table.hpp's checked TOML table.
namespace lab_toml {
class Table;
}
// [specimen]: every key, then finish() (unknown keys refused); a lab reads its own keys first.
void read_specimen_table(lab_toml::Table& t, TriaxialScenario& s);
// The loading keys of [test] (rate, damping, stop, consolidation, records, threads); no finish().
void read_loading_keys(lab_toml::Table& t, TriaxialSpec& p);

} // namespace rl
