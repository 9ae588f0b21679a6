// The bore-pressure curve of an injection run (thesis ch. III Fig. III.7b): history.csv's
// `injection_pressure` against time, with the stages the lab found (summary.json "injection"
// "stages", docs/HYDROFRAC.md) marked: alpha1 (first crack at the bore), the breakdown peak p_b,
// the drop (a through fracture), the end of the propagation; and Eq. III.13's p_b as a level.
#pragma once

#include <string>

#include "render/backend/render_context.hpp"

namespace rl::render {

// Writes `png`; throws std::runtime_error naming the file when the run has no injection
// history or summary.
void injection_pressure_plot(const std::string& run_dir, const std::string& png, int width,
                             int height, Backend backend = Backend::Auto);

} // namespace rl::render
