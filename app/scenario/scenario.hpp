// Scenario files (TOML) -> a Scene, run options and probes. Every key is checked: an unknown key,
// a wrong type, a missing value or a nonsensical one (negative radius...) stops before any work
// with the file, the line and what was expected. docs/SCENARIOS.md lists the keys.
#pragma once

#include "core/scene.hpp"
#include "lab/probe.hpp"
#include "lab/run.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rl {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ProbeSpec {
  std::string type; // impact | rolling | incline | settle | energy
  long a = -1, b = -1, wall = -1;
  double settle_time = 0, ke_per_particle = 0, min_time = 0;
};

struct Scenario {
  std::string path, title;
  Scene scene;
  RunOptions run;
  std::vector<ProbeSpec> probes;
  std::string frames; // [output] frames: render this field (displacement|cracks|forces) per snapshot
};

Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& text, const std::string& source_name);
std::vector<std::unique_ptr<Probe>> make_probes(const Scenario& s);

} // namespace rl
