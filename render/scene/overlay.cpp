#include "render/scene/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vtkActor2D.h>
#include <vtkCoordinate.h>
#include <vtkLookupTable.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

namespace rl::render {
namespace {

int font_px(int window_height, double fraction) {
  return std::max(10, static_cast<int>(window_height * fraction));
}

} // namespace

void apply_font(vtkTextProperty* t, bool bold) {
  // VTK's built-in Arial has no Greek (ε, σ) or µ; DejaVu Sans (fonts-dejavu-core) has.
  static const char* regular = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  static const char* heavy = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
  const char* file = bold ? heavy : regular;
  if (std::filesystem::exists(file)) {
    t->SetFontFamily(VTK_FONT_FILE);
    t->SetFontFile(file);
  } else {
    t->SetFontFamilyToArial();
  }
}

namespace {

void style(vtkTextProperty* t, int size, const Rgb& c, bool bold) {
  apply_font(t, bold);
  t->SetFontSize(size);
  t->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
  t->SetBold(bold);
  t->SetItalic(false);
  t->SetShadow(false);
}

} // namespace

void add_title(vtkRenderer* ren, const std::string& text, int h) {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(text.c_str());
  style(t->GetTextProperty(), font_px(h, 0.03), palette::text, true);
  t->GetTextProperty()->SetVerticalJustificationToTop();
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  t->SetPosition(0.012, 0.85);
  ren->AddActor2D(t);
}

void add_caption(vtkRenderer* ren, const std::string& text, int h) {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(text.c_str());
  style(t->GetTextProperty(), font_px(h, 0.022), palette::text, false);
  t->GetTextProperty()->SetVerticalJustificationToTop();
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  t->SetPosition(0.03, 0.985);
  ren->AddActor2D(t);
}

void add_colour_bar(vtkRenderer* ren, vtkLookupTable* lut, const std::string& quantity,
                    const DisplayUnit& unit, int h) {
  // The bar reads a copy of the table in display units, so the labels are the printed numbers.
  auto shown = vtkSmartPointer<vtkLookupTable>::New();
  shown->DeepCopy(lut);
  shown->SetRange(lut->GetRange()[0] * unit.factor, lut->GetRange()[1] * unit.factor);
  shown->Build();
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(shown);
  const std::string title = quantity + " [" + unit.unit + "]";
  bar->SetTitle(title.c_str());
  bar->SetNumberOfLabels(6);
  // Same decimals on every label, three significant digits at the top of the range.
  const double top = std::max(std::abs(shown->GetRange()[0]), std::abs(shown->GetRange()[1]));
  const int decimals =
      top > 0 ? std::clamp(2 - static_cast<int>(std::floor(std::log10(top))), 0, 6) : 1;
  const std::string format = "%." + std::to_string(decimals) + "f";
  bar->SetLabelFormat(format.c_str());
  bar->SetOrientationToVertical();
  bar->UnconstrainedFontSizeOn();
  bar->SetTextPositionToSucceedScalarBar(); // labels right of the bar, into the free panel
  bar->SetVerticalTitleSeparation(static_cast<int>(h * 0.012));
  style(bar->GetTitleTextProperty(), font_px(h, 0.026), palette::text, true);
  style(bar->GetLabelTextProperty(), font_px(h, 0.022), palette::text, false);
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  // The bar owns its side panel (a renderer of its own), so it fills most of it.
  bar->SetPosition(0.08, 0.08);
  bar->SetPosition2(0.84, 0.84);
  bar->SetBarRatio(0.28);
  bar->SetTextPad(6);
  bar->DrawFrameOff();
  ren->AddActor2D(bar);
}

void add_legend(vtkRenderer* ren, const std::vector<std::pair<Rgb, std::string>>& entries, int h) {
  const double step = 0.045;
  double y = 0.92;
  for (const auto& [rgb, label] : entries) {
    auto t = vtkSmartPointer<vtkTextActor>::New();
    t->SetInput(label.c_str());
    style(t->GetTextProperty(), font_px(h, 0.024), rgb, true);
    t->GetTextProperty()->SetVerticalJustificationToTop();
    t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    t->SetPosition(0.04, y);
    ren->AddActor2D(t);
    y -= step;
  }
}

} // namespace rl::render
