#include "render/scene/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vtkCamera.h>
#include <vtkRenderer.h>

namespace rl::render {
namespace {

Vec3d normalised(Vec3d v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3d& a, const Vec3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

} // namespace

CameraPreset parse_camera(const std::string& name) {
  if (name == "auto") return CameraPreset::Auto;
  if (name == "iso") return CameraPreset::Iso;
  if (name == "front") return CameraPreset::Front;
  if (name == "side") return CameraPreset::Side;
  if (name == "top") return CameraPreset::Top;
  throw std::runtime_error("camera '" + name + "': expected auto, iso, front, side or top");
}

const char* camera_name(CameraPreset p) {
  switch (p) {
  case CameraPreset::Auto:
    return "auto";
  case CameraPreset::Iso:
    return "iso";
  case CameraPreset::Front:
    return "front";
  case CameraPreset::Side:
    return "side";
  case CameraPreset::Top:
    return "top";
  }
  return "?";
}

CameraPreset resolve_camera(CameraPreset p, bool two_d) {
  if (p != CameraPreset::Auto) return p;
  return two_d ? CameraPreset::Top : CameraPreset::Iso;
}

ViewBasis view_basis(CameraPreset p) {
  Vec3d dir, up;
  switch (p) {
  case CameraPreset::Top:
    dir = {0, 0, -1};
    up = {0, 1, 0};
    break;
  case CameraPreset::Front:
    dir = {0, 1, 0};
    up = {0, 0, 1};
    break;
  case CameraPreset::Side:
    dir = {-1, 0, 0};
    up = {0, 0, 1};
    break;
  case CameraPreset::Iso:
  case CameraPreset::Auto:
  default:
    dir = normalised({-1.0, 1.6, -0.75});
    up = {0, 0, 1};
    break;
  }
  // Make `up` orthogonal to the view direction.
  const double d = dot(up, dir);
  up = normalised({up[0] - d * dir[0], up[1] - d * dir[1], up[2] - d * dir[2]});
  return {dir, up, cross(dir, up)};
}

double fit_camera(vtkRenderer* ren, const double b[6], CameraPreset p, double aspect,
                  double margin) {
  const ViewBasis v = view_basis(p);
  const Vec3d c{0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  double half_w = 0, half_h = 0, half_d = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec3d corner{b[i & 1], b[2 + ((i >> 1) & 1)], b[4 + ((i >> 2) & 1)]};
    const Vec3d r{corner[0] - c[0], corner[1] - c[1], corner[2] - c[2]};
    half_w = std::max(half_w, std::abs(dot(r, v.right)));
    half_h = std::max(half_h, std::abs(dot(r, v.up)));
    half_d = std::max(half_d, std::abs(dot(r, v.dir)));
  }
  double scale = std::max(half_h, half_w / aspect) * margin;
  if (!(scale > 0)) scale = 1.0;
  const double dist = 4.0 * (half_d + scale) + 1e-9;
  auto* cam = ren->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(c.data());
  cam->SetPosition(c[0] - dist * v.dir[0], c[1] - dist * v.dir[1], c[2] - dist * v.dir[2]);
  cam->SetViewUp(v.up.data());
  cam->SetParallelScale(scale);
  // Generous depth range: walls may reach beyond the fitted bounds.
  cam->SetClippingRange(0.25 * dist, 2.0 * dist);
  return scale;
}

} // namespace rl::render
