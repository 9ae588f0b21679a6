// Walls from summary.json as surfaces: translucent so they never hide the specimen.
#pragma once

#include <vector>
#include <vtkSmartPointer.h>

#include "render/io/run_dir.hpp"

class vtkPolyData;
class vtkRenderer;

namespace rl::render {

// One surface per wall; infinite planes are drawn as squares spanning `bounds` (the particles'
// bounding box) a little beyond. Cell data `wall` = index into `walls`.
vtkSmartPointer<vtkPolyData> wall_geometry(const std::vector<Wall>& walls, const double bounds[6]);

void add_walls(vtkRenderer* ren, const std::vector<Wall>& walls, const double bounds[6],
               double opacity = 0.18);

// Bounds of the particles grown to include the finite walls (for camera fitting).
void grow_bounds_by_walls(const std::vector<Wall>& walls, double bounds[6]);

} // namespace rl::render
