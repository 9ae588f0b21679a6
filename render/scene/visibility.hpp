// CPU occlusion culling of spheres for a parallel view.
//
// Why: llvmpipe shades every impostor fragment (they write gl_FragDepth, so there is no early
// depth test), and a dense specimen is ~20 particles deep. Drawing only the spheres that can own a
// pixel cuts the fragment work by an order of magnitude, which is what makes 20k spheres at
// 1280x720 fit in the frame budget. The CPU pass rasterises the same discs GL will draw (the
// pixel-quantised diameter of point_diameter_px, the same sphere depth profile VTK's impostor
// shader writes) with a quarter-pixel safety margin: occluders shrunk by it, candidates grown by
// it. A sphere is dropped only if, at every pixel it could cover, another sphere is in front.
#pragma once

#include <array>
#include <vector>

#include "render/scene/camera.hpp"

namespace rl::render {

struct ViewMapping {
  ViewBasis basis;
  Vec3d focal{};
  double parallel_scale = 1.0; // half visible height, world units
  int width = 0, height = 0;   // viewport pixels
  double pixels_per_unit() const { return 0.5 * height / parallel_scale; }
};

// GL point size (pixels) used for a sphere of world radius r: diameters in half-pixel classes.
double point_diameter_px(double r, double pixels_per_unit);

// xyz: 3 doubles per sphere; r: radii. Returns 1 for spheres that may be visible.
std::vector<char> visible_spheres(const std::vector<double>& xyz, const std::vector<double>& r,
                                  const ViewMapping& view);

} // namespace rl::render
