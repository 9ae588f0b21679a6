// 2D hydraulic runs: fluid domains coloured by pressure, pipes, the borehole outline.
#pragma once

#include <optional>
#include <utility>

#include "render/io/run_dir.hpp"

class vtkPolyData;
class vtkRenderer;
class vtkLookupTable;

namespace rl::render {

// Range of the `pressure` cell data over the fluid domains (polygons) only.
std::pair<double, double> pressure_range(vtkPolyData* fluid);

// Adds the domains (coloured through `lut`), the pipes (thin dark lines) and the borehole.
void add_fluid(vtkRenderer* ren, vtkPolyData* fluid, vtkLookupTable* lut,
               const std::optional<Borehole>& borehole);

} // namespace rl::render
