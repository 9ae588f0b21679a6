#include "fields.hpp"

#include <algorithm>
#include <cmath>

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

namespace rocklab::gui {

std::string add_colour_arrays(vtkUnstructuredGrid& grid) {
  vtkPointData* pd = grid.GetPointData();
  std::string missing;
  for (const Field& f : kFields) {
    vtkDataArray* src = pd->GetArray(f.source);
    if (!src) {
      if (missing.empty()) missing = f.label;
      continue;
    }
    if (src->GetNumberOfComponents() == 1) continue; // already a scalar, colour by it directly
    vtkNew<vtkDoubleArray> mag;
    mag->SetName(f.colour_by);
    const vtkIdType n = src->GetNumberOfTuples();
    const int nc = src->GetNumberOfComponents();
    mag->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) {
      double s = 0.0;
      for (int c = 0; c < nc; ++c) {
        const double v = src->GetComponent(i, c);
        s += v * v;
      }
      mag->SetValue(i, std::sqrt(s));
    }
    pd->AddArray(mag);
  }
  return missing;
}

void Range::include(double lo, double hi) {
  if (empty) {
    min = lo;
    max = hi;
    empty = false;
  } else {
    min = std::min(min, lo);
    max = std::max(max, hi);
  }
}

} // namespace rocklab::gui
