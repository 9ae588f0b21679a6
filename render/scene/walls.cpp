#include "render/scene/walls.hpp"

#include <algorithm>
#include <cmath>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "render/scene/colour.hpp"

namespace rl::render {
namespace {

Vec3 unit(Vec3 a) {
  const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(l > 0)) return {0, 0, 1};
  return {a[0] / l, a[1] / l, a[2] / l};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
void perpendicular(const Vec3& n, Vec3& a, Vec3& b) {
  a = unit(cross(n, std::abs(n[0]) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  b = cross(n, a);
}
Vec3 at(const Vec3& p, const Vec3& a, double s, const Vec3& b, double t) {
  return {p[0] + s * a[0] + t * b[0], p[1] + s * a[1] + t * b[1], p[2] + s * a[2] + t * b[2]};
}

} // namespace

vtkSmartPointer<vtkPolyData> wall_geometry(const std::vector<Wall>& walls, const double bd[6]) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto index = vtkSmartPointer<vtkIntArray>::New();
  index->SetName("wall");
  const double diag =
      std::sqrt((bd[1] - bd[0]) * (bd[1] - bd[0]) + (bd[3] - bd[2]) * (bd[3] - bd[2]) +
                (bd[5] - bd[4]) * (bd[5] - bd[4]));
  auto quad = [&](const Vec3& p, const Vec3& a, double ha, const Vec3& b, double hb, int w) {
    vtkIdType ids[4];
    ids[0] = pts->InsertNextPoint(at(p, a, -ha, b, -hb).data());
    ids[1] = pts->InsertNextPoint(at(p, a, ha, b, -hb).data());
    ids[2] = pts->InsertNextPoint(at(p, a, ha, b, hb).data());
    ids[3] = pts->InsertNextPoint(at(p, a, -ha, b, hb).data());
    polys->InsertNextCell(4, ids);
    index->InsertNextValue(w);
  };
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    const int wi = static_cast<int>(w);
    switch (wall.type) {
    case Wall::Type::Plane: {
      Vec3 a, b;
      perpendicular(unit(wall.normal), a, b);
      const double h = 0.4 * (diag > 0 ? diag : 1.0); // a floor a little wider than the box
      quad(wall.point, a, h, b, h, wi);
      break;
    }
    case Wall::Type::Rectangle:
      quad(wall.point, unit(wall.u), wall.half_extent[0], unit(wall.v), wall.half_extent[1], wi);
      break;
    case Wall::Type::Disk: {
      Vec3 a, b;
      perpendicular(unit(wall.normal), a, b);
      constexpr int seg = 48;
      vtkIdType ids[seg];
      for (int k = 0; k < seg; ++k) {
        const double t = 2.0 * M_PI * k / seg;
        ids[k] = pts->InsertNextPoint(
            at(wall.point, a, wall.radius * std::cos(t), b, wall.radius * std::sin(t)).data());
      }
      polys->InsertNextCell(seg, ids);
      index->InsertNextValue(wi);
      break;
    }
    case Wall::Type::Cylinder: {
      const Vec3 ax = unit(wall.axis);
      Vec3 a, b;
      perpendicular(ax, a, b);
      constexpr int seg = 48;
      const Vec3 bottom = at(wall.point, ax, -wall.half_length, a, 0.0);
      const Vec3 top = at(wall.point, ax, wall.half_length, a, 0.0);
      for (int k = 0; k < seg; ++k) {
        const double t0 = 2.0 * M_PI * k / seg, t1 = 2.0 * M_PI * (k + 1) / seg;
        const double r = wall.radius;
        vtkIdType ids[4];
        ids[0] = pts->InsertNextPoint(at(bottom, a, r * std::cos(t0), b, r * std::sin(t0)).data());
        ids[1] = pts->InsertNextPoint(at(bottom, a, r * std::cos(t1), b, r * std::sin(t1)).data());
        ids[2] = pts->InsertNextPoint(at(top, a, r * std::cos(t1), b, r * std::sin(t1)).data());
        ids[3] = pts->InsertNextPoint(at(top, a, r * std::cos(t0), b, r * std::sin(t0)).data());
        polys->InsertNextCell(4, ids);
        index->InsertNextValue(wi);
      }
      break;
    }
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(index);
  return pd;
}

void add_walls(vtkRenderer* ren, const std::vector<Wall>& walls, const double bounds[6],
               double opacity) {
  if (walls.empty()) return;
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(wall_geometry(walls, bounds));
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  auto* p = actor->GetProperty();
  p->SetColor(palette::wall[0] / 255.0, palette::wall[1] / 255.0, palette::wall[2] / 255.0);
  p->SetOpacity(opacity);
  p->BackfaceCullingOff();
  ren->AddActor(actor);
}

void grow_bounds_by_walls(const std::vector<Wall>& walls, double b[6]) {
  auto grow = [&](const Vec3& p) {
    for (int k = 0; k < 3; ++k) {
      b[2 * k] = std::min(b[2 * k], p[k]);
      b[2 * k + 1] = std::max(b[2 * k + 1], p[k]);
    }
  };
  for (const auto& w : walls) {
    if (w.type == Wall::Type::Plane) continue; // infinite: would swallow the specimen
    if (w.type == Wall::Type::Rectangle) {
      const Vec3 u = unit(w.u), v = unit(w.v);
      for (int s : {-1, 1})
        for (int t : {-1, 1})
          grow(at(w.point, u, s * w.half_extent[0], v, t * w.half_extent[1]));
    } else if (w.type == Wall::Type::Cylinder) {
      const Vec3 ax = unit(w.axis);
      Vec3 a, bb;
      perpendicular(ax, a, bb);
      for (int s : {-1, 1})
        for (int k = 0; k < 8; ++k) {
          const double t = 2.0 * M_PI * k / 8;
          const Vec3 c = at(w.point, ax, s * w.half_length, a, 0.0);
          grow(at(c, a, w.radius * std::cos(t), bb, w.radius * std::sin(t)));
        }
    } else {
      Vec3 a, bb;
      perpendicular(unit(w.normal), a, bb);
      for (int s : {-1, 1})
        for (int t : {-1, 1})
          grow(at(w.point, a, s * w.radius, bb, t * w.radius));
    }
  }
}

} // namespace rl::render
