#include "render/scene/forces.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "render/scene/colour.hpp"

namespace rl::render {

double max_abs_normal_force(vtkPolyData* contacts) {
  auto* f = contacts ? contacts->GetCellData()->GetArray("normal_force") : nullptr;
  double m = 0.0;
  if (!f) return m;
  for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
    m = std::max(m, std::abs(f->GetComponent(i, 0)));
  return m;
}

ForceChainStats add_force_chains(vtkRenderer* ren, vtkPolyData* contacts, double force_scale,
                                 double min_fraction, double max_width_px) {
  ForceChainStats st;
  auto* f = contacts->GetCellData()->GetArray("normal_force");
  st.max_abs = max_abs_normal_force(contacts);
  const double scale = force_scale > 0 ? force_scale : st.max_abs;
  if (!f || !(scale > 0)) return st;
  constexpr int classes = 6; // line width is per actor: a few width classes look continuous
  // key: class * 2 + (tension ? 1 : 0)
  std::map<int, vtkSmartPointer<vtkCellArray>> lines;
  vtkIdType n_cells = contacts->GetNumberOfCells();
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < n_cells; ++c) {
    const double fn = f->GetComponent(c, 0);
    const double rel = std::min(1.0, std::abs(fn) / scale);
    // The cut-off is relative to this snapshot's largest force: a series-wide scale set by an
    // impact would otherwise hide every chain of the settled state.
    if (std::abs(fn) < min_fraction * st.max_abs || fn == 0.0) continue;
    contacts->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 2) continue;
    const int cls = std::min(classes - 1, static_cast<int>(rel * classes));
    const bool tension = fn < 0; // OUTPUTS.md: compression positive
    auto& ca = lines[cls * 2 + (tension ? 1 : 0)];
    if (!ca) ca = vtkSmartPointer<vtkCellArray>::New();
    ca->InsertNextCell(ids);
    ++(tension ? st.tension : st.compression);
  }
  for (const auto& [key, ca] : lines) {
    const int cls = key / 2;
    const bool tension = key % 2 == 1;
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->SetPoints(contacts->GetPoints());
    pd->SetLines(ca);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(pd);
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    auto* p = actor->GetProperty();
    const Rgb& c = tension ? palette::tension : palette::compression;
    p->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    p->SetLineWidth(static_cast<float>(1.0 + (max_width_px - 1.0) * (cls + 0.5) / classes));
    p->SetRenderLinesAsTubes(true);
    p->SetAmbient(0.4);
    p->SetDiffuse(0.6);
    ren->AddActor(actor);
  }
  return st;
}

} // namespace rl::render
