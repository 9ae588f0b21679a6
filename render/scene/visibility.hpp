// CPU occlusion culling of spheres for a parallel view.
//
// Why: llvmpipe shades every impostor fragment (they write gl_FragDepth, so there is no early
// depth test), and a dense specimen is ~20 particles deep. Drawing only the spheres that can own a
// pixel cuts the fragment work by an order of magnitude, which is what makes 20k spheres at
// 1280x720 fit in the frame budget. The test is conservative: occluders are shrunk by a pixel and
// candidates grown by a pixel, so a sphere that VTK would show is never dropped.
#pragma once

#include <array>
#include <vector>

#include "render/scene/camera.hpp"

namespace rl::render {

struct ViewMapping {
  ViewBasis basis;
  Vec3d focal{};
  double parallel_scale = 1.0;  // half visible height, world units
  int width = 0, height = 0;    // viewport pixels
  double pixels_per_unit() const { return 0.5 * height / parallel_scale; }
};

// xyz: 3 doubles per sphere; r: radii. Returns 1 for spheres that may be visible.
std::vector<char> visible_spheres(const std::vector<double>& xyz, const std::vector<double>& r,
                                  const ViewMapping& view);

}  // namespace rl::render
