// Fluid outputs of 2D hydraulic runs (docs/OUTPUTS.md "Fluid snapshot"): the network as VTK XML
// PolyData (domain polygons with pressure and volume, pipe lines with aperture and flow rate),
// and the summary.json blocks "fluid" and "borehole".
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace rl {

class Simulation;

// snapshots/fluid_NNNNNN.vtp. Requires sim.fluid().
void write_fluid_vtp(const std::string& path, const Simulation& sim);

// summary.json "fluid": counts, readings, bore pressure (now, peak and its time), the fluid
// balance, sub-step counts, breakage exchanges, permeability (Eq. III.12). Requires sim.fluid().
nlohmann::json fluid_json(const Simulation& sim);

// summary.json "borehole": {"center": [x, y, z], "radius": r} (render draws it), or null without
// a bore. The radius is the one the lab gave, else that of a circle of the bore domain's area.
nlohmann::json borehole_json(const Simulation& sim);

} // namespace rl
