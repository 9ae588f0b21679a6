#include "render/scene/particles.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

namespace rl::render {

SphereSet spheres_of(vtkUnstructuredGrid* grid) {
  SphereSet s;
  const vtkIdType n = grid->GetNumberOfPoints();
  s.xyz.resize(static_cast<std::size_t>(3 * n));
  s.r.resize(static_cast<std::size_t>(n));
  auto* rad = grid->GetPointData()->GetArray("radius");
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    s.xyz[3 * i] = p[0];
    s.xyz[3 * i + 1] = p[1];
    s.xyz[3 * i + 2] = p[2];
    s.r[i] = rad ? rad->GetComponent(i, 0) : 0.0;
  }
  return s;
}

std::array<double, 6> camera_box(const SphereSet& set) {
  std::array<double, 6> box{0, 0, 0, 0, 0, 0};
  const std::size_t n = set.size();
  if (n == 0) return box;
  double max_r = 0.0;
  for (double r : set.r)
    max_r = std::max(max_r, r);
  const std::size_t cut = n < 500 ? 0 : n / 100;
  std::vector<double> c(n);
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < n; ++i)
      c[i] = set.xyz[3 * i + k];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(cut), c.end());
    const double lo = c[cut];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n - 1 - cut), c.end());
    const double hi = c[n - 1 - cut];
    box[2 * k] = lo - max_r;
    box[2 * k + 1] = hi + max_r;
  }
  return box;
}

Component parse_component(const std::string& name) {
  if (name == "mag" || name == "magnitude") return Component::Magnitude;
  if (name == "x") return Component::X;
  if (name == "y") return Component::Y;
  if (name == "z") return Component::Z;
  throw std::runtime_error("component '" + name + "': expected mag, x, y or z");
}

const char* component_label(Component c) {
  switch (c) {
  case Component::Magnitude:
    return "|u|";
  case Component::X:
    return "u_x";
  case Component::Y:
    return "u_y";
  case Component::Z:
    return "u_z";
  }
  return "u";
}

std::vector<double> point_values(vtkUnstructuredGrid* grid, const std::string& name,
                                 const std::string& where) {
  auto* a = grid->GetPointData()->GetArray(name.c_str());
  if (!a || a->GetNumberOfComponents() != 1)
    throw std::runtime_error(where + ": point data has no 1-component array '" + name + "'");
  std::vector<double> out(static_cast<std::size_t>(grid->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    out[static_cast<std::size_t>(i)] = a->GetComponent(i, 0);
  return out;
}

std::vector<double> displacement_values(vtkUnstructuredGrid* grid, Component c,
                                        vtkUnstructuredGrid* reference, const std::string& where) {
  auto* u = grid->GetPointData()->GetArray("displacement");
  if (!u || u->GetNumberOfComponents() != 3)
    throw std::runtime_error(where + ": point data has no 3-component array 'displacement'");
  const vtkIdType n = grid->GetNumberOfPoints();
  std::vector<double> ref_u; // per particle of `grid`
  if (reference) {
    auto* ru = reference->GetPointData()->GetArray("displacement");
    auto* rid = reference->GetPointData()->GetArray("id");
    auto* id = grid->GetPointData()->GetArray("id");
    if (!ru || !rid || !id)
      throw std::runtime_error(where + ": a reference state needs point arrays 'id' and "
                                       "'displacement' in both snapshots");
    std::unordered_map<long long, vtkIdType> index;
    index.reserve(static_cast<std::size_t>(reference->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < reference->GetNumberOfPoints(); ++i)
      index.emplace(static_cast<long long>(rid->GetComponent(i, 0)), i);
    ref_u.assign(static_cast<std::size_t>(3 * n), 0.0);
    for (vtkIdType i = 0; i < n; ++i) {
      auto it = index.find(static_cast<long long>(id->GetComponent(i, 0)));
      if (it == index.end()) continue;
      for (int k = 0; k < 3; ++k)
        ref_u[3 * i + k] = ru->GetComponent(it->second, k);
    }
  }
  std::vector<double> out(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double d[3];
    u->GetTuple(i, d);
    if (!ref_u.empty())
      for (int k = 0; k < 3; ++k)
        d[k] -= ref_u[3 * i + k];
    switch (c) {
    case Component::Magnitude:
      out[i] = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      break;
    case Component::X:
      out[i] = d[0];
      break;
    case Component::Y:
      out[i] = d[1];
      break;
    case Component::Z:
      out[i] = d[2];
      break;
    }
  }
  return out;
}

void colour_by(SphereSet& set, const std::vector<double>& values, vtkLookupTable* lut) {
  set.rgb.resize(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    const unsigned char* c = lut->MapValue(values[i]);
    set.rgb[i] = {c[0], c[1], c[2]};
  }
}

void colour_all(SphereSet& set, const Rgb& rgb) {
  set.rgb.assign(set.size(), rgb);
}

SphereSet cut_behind(const SphereSet& set, const Vec3d& p, const Vec3d& dir) {
  SphereSet out;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const double s = (set.xyz[3 * i] - p[0]) * dir[0] + (set.xyz[3 * i + 1] - p[1]) * dir[1] +
                     (set.xyz[3 * i + 2] - p[2]) * dir[2];
    if (s < 0.0) continue;
    out.xyz.insert(out.xyz.end(), &set.xyz[3 * i], &set.xyz[3 * i] + 3);
    out.r.push_back(set.r[i]);
    if (!set.rgb.empty()) out.rgb.push_back(set.rgb[i]);
  }
  return out;
}

std::size_t add_spheres(vtkRenderer* ren, const SphereSet& set, const ViewMapping& view,
                        const SphereStyle& style) {
  if (set.size() == 0) return 0;
  const std::vector<char> keep =
      style.cull ? visible_spheres(set.xyz, set.r, view) : std::vector<char>(set.size(), 1);
  // Group by diameter in half-pixel classes: GL point size is a per-draw state.
  const double ppu = view.pixels_per_unit();
  std::map<int, std::vector<std::size_t>> classes;
  for (std::size_t i = 0; i < set.size(); ++i)
    if (keep[i]) {
      const int key = static_cast<int>(std::lround(2.0 * point_diameter_px(set.r[i], ppu)));
      classes[key].push_back(i);
    }
  std::size_t drawn = 0;
  for (const auto& [key, members] : classes) {
    const auto m = static_cast<vtkIdType>(members.size());
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetDataTypeToFloat();
    pts->SetNumberOfPoints(m);
    auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgb->SetName("rgb");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(m);
    auto conn = vtkSmartPointer<vtkIdTypeArray>::New();
    conn->SetNumberOfValues(m);
    auto offs = vtkSmartPointer<vtkIdTypeArray>::New();
    offs->SetNumberOfValues(m + 1);
    for (vtkIdType j = 0; j < m; ++j) {
      const std::size_t i = members[static_cast<std::size_t>(j)];
      pts->SetPoint(j, set.xyz[3 * i], set.xyz[3 * i + 1], set.xyz[3 * i + 2]);
      const Rgb& c = set.rgb.empty() ? palette::specimen : set.rgb[i];
      rgb->SetTypedTuple(j, c.data());
      conn->SetValue(j, j);
      offs->SetValue(j, j);
    }
    offs->SetValue(m, m);
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    verts->SetData(offs, conn);
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->SetPoints(pts);
    pd->SetVerts(verts);
    pd->GetPointData()->SetScalars(rgb);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(pd);
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    auto* prop = actor->GetProperty();
    prop->SetRenderPointsAsSpheres(true);
    prop->SetPointSize(0.5f * static_cast<float>(key));
    prop->SetAmbient(0.25);
    prop->SetDiffuse(0.75);
    prop->SetSpecular(0.15);
    prop->SetSpecularPower(20);
    prop->SetOpacity(style.opacity);
    ren->AddActor(actor);
    drawn += members.size();
  }
  return drawn;
}

} // namespace rl::render
