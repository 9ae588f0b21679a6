#include "render/scene/cracks.hpp"

#include <cmath>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

namespace rl::render {
namespace {

void basis_perpendicular(const Vec3& n, Vec3& a, Vec3& b) {
  // Pick the axis least aligned with n to start the Gram–Schmidt step.
  Vec3 t = std::abs(n[0]) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const double d = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
  a = {t[0] - d * n[0], t[1] - d * n[1], t[2] - d * n[2]};
  const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (auto& x : a)
    x /= la;
  b = {n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
}

} // namespace

Rgb crack_colour(const Crack& c) {
  if (c.joint) return c.shear ? palette::shear_joint : palette::tensile_joint;
  return c.shear ? palette::shear_matrix : palette::tensile_matrix;
}

CrackCounts count_cracks(const std::vector<Crack>& cracks, double t_max) {
  CrackCounts k;
  for (const auto& c : cracks) {
    if (c.time > t_max) continue;
    if (c.joint)
      ++(c.shear ? k.shear_joint : k.tensile_joint);
    else
      ++(c.shear ? k.shear_matrix : k.tensile_matrix);
  }
  return k;
}

vtkSmartPointer<vtkPolyData> crack_geometry(const std::vector<Crack>& cracks, double t_max,
                                            bool two_d, double scale) {
  constexpr int sides = 16;
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
  rgb->SetName("rgb");
  rgb->SetNumberOfComponents(3);
  auto mode = vtkSmartPointer<vtkUnsignedCharArray>::New();
  mode->SetName("mode");
  auto family = vtkSmartPointer<vtkUnsignedCharArray>::New();
  family->SetName("family");
  auto time = vtkSmartPointer<vtkDoubleArray>::New();
  time->SetName("time");
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName("radius");
  for (const auto& c : cracks) {
    if (c.time > t_max) continue;
    const double nl = std::sqrt(c.n[0] * c.n[0] + c.n[1] * c.n[1] + c.n[2] * c.n[2]);
    if (!(nl > 0)) continue; // a zero normal has no orientation to draw
    const Vec3 n{c.n[0] / nl, c.n[1] / nl, c.n[2] / nl};
    const double R = c.radius * scale;
    if (two_d) {
      // In-plane direction across the bond: the crack trace.
      double tx = -n[1], ty = n[0];
      const double tl = std::hypot(tx, ty);
      if (!(tl > 0)) continue;
      tx /= tl;
      ty /= tl;
      const vtkIdType a = pts->InsertNextPoint(c.x[0] - R * tx, c.x[1] - R * ty, c.x[2]);
      const vtkIdType b = pts->InsertNextPoint(c.x[0] + R * tx, c.x[1] + R * ty, c.x[2]);
      const vtkIdType ids[2] = {a, b};
      lines->InsertNextCell(2, ids);
    } else {
      Vec3 e1, e2;
      basis_perpendicular(n, e1, e2);
      vtkIdType ids[sides];
      for (int k = 0; k < sides; ++k) {
        const double ang = 2.0 * M_PI * k / sides;
        const double ca = std::cos(ang) * R, sa = std::sin(ang) * R;
        ids[k] =
            pts->InsertNextPoint(c.x[0] + ca * e1[0] + sa * e2[0], c.x[1] + ca * e1[1] + sa * e2[1],
                                 c.x[2] + ca * e1[2] + sa * e2[2]);
      }
      polys->InsertNextCell(sides, ids);
    }
    const Rgb col = crack_colour(c);
    rgb->InsertNextTypedTuple(col.data());
    mode->InsertNextValue(c.shear ? 1 : 0);
    family->InsertNextValue(c.joint ? 1 : 0);
    time->InsertNextValue(c.time);
    radius->InsertNextValue(c.radius);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  // A polydata orders cells verts, lines, polys: only one kind is filled, so cell data lines up.
  if (two_d)
    pd->SetLines(lines);
  else
    pd->SetPolys(polys);
  for (auto* a : {static_cast<vtkDataArray*>(rgb), static_cast<vtkDataArray*>(mode),
                  static_cast<vtkDataArray*>(family), static_cast<vtkDataArray*>(time),
                  static_cast<vtkDataArray*>(radius)})
    pd->GetCellData()->AddArray(a);
  pd->GetCellData()->SetActiveScalars("rgb");
  return pd;
}

CrackCounts add_cracks(vtkRenderer* ren, const std::vector<Crack>& cracks, double t_max, bool two_d,
                       double scale) {
  auto pd = crack_geometry(cracks, t_max, two_d, scale);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(pd);
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  auto* p = actor->GetProperty();
  // Mostly ambient: a disc seen at a grazing angle must keep its category colour.
  p->SetAmbient(0.55);
  p->SetDiffuse(0.45);
  p->SetSpecular(0.0);
  p->SetLineWidth(3.0f);
  p->BackfaceCullingOff();
  ren->AddActor(actor);
  return count_cracks(cracks, t_max);
}

} // namespace rl::render
