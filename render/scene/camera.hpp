// Camera presets. Parallel projection throughout: report figures are read as drawings, and the
// sphere impostors are sized in pixels (exact only without perspective).
#pragma once

#include <array>
#include <string>

class vtkRenderer;

namespace rl::render {

using Vec3d = std::array<double, 3>;

// Specimens are loaded along z (OUTPUTS.md "Render notes"); 2D runs lie in the z = 0 plane.
enum class CameraPreset {
  Auto,  // Top for 2D runs, Iso otherwise
  Iso,   // from (+x, -y, +z), z up: the whole-specimen view
  Front, // along +y, z up: the central section view (x–z plane)
  Side,  // along -x, z up (y–z plane)
  Top    // along -z, y up: 2D runs
};
CameraPreset parse_camera(const std::string& name); // throws on unknown names
const char* camera_name(CameraPreset p);
CameraPreset resolve_camera(CameraPreset p, bool two_d);

struct ViewBasis {
  Vec3d dir;   // viewing direction (camera → scene), unit
  Vec3d up;    // screen up, unit
  Vec3d right; // screen right, unit
};
ViewBasis view_basis(CameraPreset resolved);

// Points `ren`'s camera along the preset and fits `bounds` (xmin,xmax,ymin,ymax,zmin,zmax) into a
// viewport of the given pixel aspect (width/height) with a small margin. Returns the parallel scale
// (half the visible height in world units).
double fit_camera(vtkRenderer* ren, const double bounds[6], CameraPreset resolved, double aspect,
                  double margin = 1.08);

} // namespace rl::render
