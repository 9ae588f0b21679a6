#include "render/scene/pressure.hpp"

#include <cmath>
#include <limits>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

namespace rl::render {
namespace {

// Cell ids of a polydata run verts, lines, polys, strips: the first polygon's id.
vtkIdType first_poly_id(vtkPolyData* pd) {
  return pd->GetNumberOfVerts() + pd->GetNumberOfLines();
}

} // namespace

std::pair<double, double> pressure_range(vtkPolyData* fluid) {
  auto* p = fluid->GetCellData()->GetArray("pressure");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const vtkIdType first = first_poly_id(fluid);
  for (vtkIdType j = 0; j < fluid->GetNumberOfPolys(); ++j) {
    const double v = p->GetComponent(first + j, 0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) return {0.0, 0.0};
  return {lo, hi};
}

void add_fluid(vtkRenderer* ren, vtkPolyData* fluid, vtkLookupTable* lut,
               const std::optional<Borehole>& borehole) {
  auto* p = fluid->GetCellData()->GetArray("pressure");
  const vtkIdType first = first_poly_id(fluid);
  if (fluid->GetNumberOfPolys() > 0) {
    auto domains = vtkSmartPointer<vtkPolyData>::New();
    domains->SetPoints(fluid->GetPoints());
    domains->SetPolys(fluid->GetPolys());
    auto values = vtkSmartPointer<vtkDoubleArray>::New();
    values->SetName("pressure");
    values->SetNumberOfValues(fluid->GetNumberOfPolys());
    for (vtkIdType j = 0; j < fluid->GetNumberOfPolys(); ++j)
      values->SetValue(j, p->GetComponent(first + j, 0));
    domains->GetCellData()->SetScalars(values);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(domains);
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetScalarModeToUseCellData();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff(); // flat map colours: read against the colour bar
    ren->AddActor(actor);
  }
  if (fluid->GetNumberOfLines() > 0) {
    auto pipes = vtkSmartPointer<vtkPolyData>::New();
    pipes->SetPoints(fluid->GetPoints());
    pipes->SetLines(fluid->GetLines());
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(pipes);
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.25, 0.25, 0.3);
    actor->GetProperty()->SetLineWidth(1.0f);
    actor->GetProperty()->LightingOff();
    ren->AddActor(actor);
  }
  if (borehole && borehole->radius > 0) {
    constexpr int seg = 96;
    auto pts = vtkSmartPointer<vtkPoints>::New();
    auto line = vtkSmartPointer<vtkCellArray>::New();
    line->InsertNextCell(seg + 1);
    for (int k = 0; k <= seg; ++k) {
      const double a = 2.0 * M_PI * k / seg;
      // Slightly above the plane so the outline wins the depth test against the domains.
      line->InsertCellPoint(pts->InsertNextPoint(
          borehole->center[0] + borehole->radius * std::cos(a),
          borehole->center[1] + borehole->radius * std::sin(a), borehole->center[2] + 1e-6));
    }
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->SetPoints(pts);
    pd->SetLines(line);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(pd);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0, 0, 0);
    actor->GetProperty()->SetLineWidth(3.0f);
    actor->GetProperty()->LightingOff();
    ren->AddActor(actor);
  }
}

} // namespace rl::render
