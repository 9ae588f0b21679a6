#include "render/scene/colour.hpp"

#include <cmath>
#include <cstdio>
#include <vtkColorTransferFunction.h>
#include <vtkLookupTable.h>

namespace rl::render {

vtkSmartPointer<vtkLookupTable> make_field_lut(double lo, double hi) {
  if (!(hi > lo)) hi = lo + (lo == 0.0 ? 1.0 : std::abs(lo) * 1e-6);
  auto ctf = vtkSmartPointer<vtkColorTransferFunction>::New();
  ctf->SetColorSpaceToRGB();
  ctf->AddRGBPoint(0.00, 0.10, 0.15, 0.75);
  ctf->AddRGBPoint(0.25, 0.00, 0.75, 0.95);
  ctf->AddRGBPoint(0.50, 0.15, 0.85, 0.25);
  ctf->AddRGBPoint(0.75, 0.98, 0.85, 0.10);
  ctf->AddRGBPoint(1.00, 0.85, 0.10, 0.08);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i) {
    double c[3];
    ctf->GetColor(static_cast<double>(i) / (n - 1), c);
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  lut->SetRange(lo, hi);
  lut->SetBelowRangeColor(lut->GetTableValue(0));
  lut->SetAboveRangeColor(lut->GetTableValue(n - 1));
  lut->Build();
  return lut;
}

DisplayUnit display_unit(const std::string& si_unit, double max_abs) {
  if (si_unit == "m") {
    if (max_abs < 1e-4) return {"µm", 1e6};
    if (max_abs < 0.1) return {"mm", 1e3};
    return {"m", 1.0};
  }
  if (si_unit == "Pa") {
    if (max_abs >= 1e8) return {"GPa", 1e-9};
    if (max_abs >= 1e5) return {"MPa", 1e-6};
    if (max_abs >= 1e2) return {"kPa", 1e-3};
    return {"Pa", 1.0};
  }
  if (si_unit == "N") {
    if (max_abs >= 1e6) return {"MN", 1e-6};
    if (max_abs >= 1e3) return {"kN", 1e-3};
    return {"N", 1.0};
  }
  return {si_unit, 1.0};
}

std::string format_time(double s) {
  char buf[64];
  const double a = std::abs(s);
  if (a == 0.0)
    std::snprintf(buf, sizeof buf, "0 s");
  else if (a < 1e-3)
    std::snprintf(buf, sizeof buf, "%.3g µs", s * 1e6);
  else if (a < 1.0)
    std::snprintf(buf, sizeof buf, "%.4g ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.4g s", s);
  return buf;
}

} // namespace rl::render
