// Anisotropy lab scenario files (TOML, samples/anisotropy/*.toml) -> a cuboid specimen, the
// matrix and smooth-joint bonds, f(phi, theta), the bedding insertion and a theta x sigma_3
// (x sigma_2) sweep. Every key is checked: unknown keys, wrong types and bad values stop with
// file:line: message before any work. docs/ANISOTROPY.md lists the keys.
#pragma once

#include "lab/anisotropy_sweep.hpp"
#include "scenario/triaxial_scenario.hpp"

#include <string>
#include <vector>

namespace rl {

struct AnisotropyScenario {
  std::string path, title;
  // [specimen] and the loading keys of [test] as the triaxial scenario reads them; base.test.bond
  // is the matrix bond ([matrix]).
  TriaxialScenario base;
  AnisotropyLabSpec lab; // lab.test = base.test; the bedding, thetas, stresses, outputs
  // Through-going joint planes added after the bedding ([[joint_plane]]: Jaeger's plane of
  // weakness, a fault); the joint parameters are [joint]'s.
  std::vector<JointPlaneSpec> planes;
  bool pictures = true; // [output] pictures: render the sweep's figures at the end
};

AnisotropyScenario load_anisotropy_scenario(const std::string& path);
AnisotropyScenario parse_anisotropy_scenario(const std::string& text,
                                             const std::string& source_name);

} // namespace rl
