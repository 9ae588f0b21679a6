// Broken bonds as discs (3D) or segments (2D runs), coloured by mode and family.
#pragma once

#include <vector>
#include <vtkSmartPointer.h>

#include "render/io/run_dir.hpp"
#include "render/scene/colour.hpp"

class vtkPolyData;
class vtkRenderer;

namespace rl::render {

Rgb crack_colour(const Crack& c);

struct CrackCounts {
  std::size_t tensile_matrix = 0, shear_matrix = 0, tensile_joint = 0, shear_joint = 0;
  std::size_t total() const { return tensile_matrix + shear_matrix + tensile_joint + shear_joint; }
};
CrackCounts count_cracks(const std::vector<Crack>& cracks, double t_max);

// Cracks broken at or before t_max: a 16-gon per crack in the plane normal to the bond normal
// (radius = bond radius × scale), or in 2D a segment across the bond in the z = 0 plane.
// Cell data: rgb (UInt8×3), mode (0 tensile, 1 shear), family (0 matrix, 1 joint), time, radius.
vtkSmartPointer<vtkPolyData> crack_geometry(const std::vector<Crack>& cracks, double t_max,
                                            bool two_d, double scale = 1.0);

// Adds the crack geometry as one opaque actor. Returns the counts drawn.
CrackCounts add_cracks(vtkRenderer* ren, const std::vector<Crack>& cracks, double t_max, bool two_d,
                       double scale = 1.0);

} // namespace rl::render
