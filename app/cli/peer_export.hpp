// `rocklab bench --export-peers DIR`: writes a bench case's particles and parameters so that the
// decks in bench/peers/ build the same case in LAMMPS, LIGGGHTS and YADE (bench/peers/README.md).
#pragma once

#include "cli/bench_cases.hpp"

#include <string>

namespace rl {
class Simulation;
}

namespace rl::cli {

// Writes DIR/<case>.lammps (LAMMPS/LIGGGHTS data file: id type diameter density x y z),
// DIR/<case>.spheres (x y z r per line, for YADE) and DIR/<case>.json (time step, skin,
// stiffnesses, friction, damping per unit reduced mass, wall planes, gravity, step counts).
// `sim` is the case's simulation right after construction (its time step and skin).
void export_peer_case(const BenchCase& bc, const Simulation& sim, const std::string& dir);

} // namespace rl::cli
