// Particles → sphere impostor actors, and the scalar fields they are coloured by.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "render/scene/colour.hpp"
#include "render/scene/visibility.hpp"

class vtkRenderer;
class vtkUnstructuredGrid;
class vtkLookupTable;

namespace rl::render {

struct SphereSet {
  std::vector<double> xyz; // 3 per sphere
  std::vector<double> r;
  std::vector<Rgb> rgb;
  std::size_t size() const { return r.size(); }
};

// Positions and radii of a particle snapshot (colours left empty).
SphereSet spheres_of(vtkUnstructuredGrid* grid);

// Box (xmin,xmax,…) holding the spheres for the camera, radii included, ignoring the 1 % most
// outlying centres on each axis (ejected particles would otherwise shrink the specimen to a dot;
// they are drawn, just possibly outside the picture). Exact min/max below 500 spheres.
std::array<double, 6> camera_box(const SphereSet& set);

enum class Component { Magnitude, X, Y, Z };
Component parse_component(const std::string& name); // "mag", "x", "y", "z"
const char* component_label(Component c);           // "|u|", "u_x", ...

// Displacement per particle (`displacement` point array), minus the displacement of the same
// particle id in `reference` when given (a later reference state: "strain interval" pictures).
// Particles absent from the reference keep their full displacement. Throws naming the array when
// it is missing.
std::vector<double> displacement_values(vtkUnstructuredGrid* grid, Component c,
                                        vtkUnstructuredGrid* reference, const std::string& where);

// The values of a one-component point array (e.g. f_coe); throws naming the array when missing.
std::vector<double> point_values(vtkUnstructuredGrid* grid, const std::string& name,
                                 const std::string& where);

// Colours `set.rgb` from `values` through the lookup table.
void colour_by(SphereSet& set, const std::vector<double>& values, vtkLookupTable* lut);
void colour_all(SphereSet& set, const Rgb& rgb);

// Keeps the spheres whose centre is behind the plane through `point` facing the camera (the
// section cut-away: looking along the normal one sees the cut face).
SphereSet cut_behind(const SphereSet& set, const Vec3d& point, const Vec3d& view_dir);

struct SphereStyle {
  double opacity = 1.0;
  // Occlusion culling as if opaque: for a translucent "ghost" this keeps the outer shell, which
  // is all a faded specimen needs to show.
  bool cull = true;
};

// Adds the set as impostor points, one actor per pixel-diameter class (the GL point size is per
// actor). Returns the number of spheres drawn after culling.
std::size_t add_spheres(vtkRenderer* ren, const SphereSet& set, const ViewMapping& view,
                        const SphereStyle& style = {});

} // namespace rl::render
