// 2D annotations: title line, colour bar with quantity and unit, categorical legend.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/scene/colour.hpp"

class vtkRenderer;
class vtkLookupTable;
class vtkTextProperty;

namespace rl::render {

// Sets a font that has the Greek letters used in titles (DejaVu Sans when installed).
void apply_font(vtkTextProperty* t, bool bold);

// Title at the top left of `ren`'s viewport (the title strip); font scaled to the window height.
void add_title(vtkRenderer* ren, const std::string& text, int window_height);

// Vertical colour bar filling `ren`'s viewport (a side panel). `lut` is in SI units; the bar shows
// values × unit.factor labelled "quantity [unit]".
void add_colour_bar(vtkRenderer* ren, vtkLookupTable* lut, const std::string& quantity,
                    const DisplayUnit& unit, int window_height);

// Legend entries (colour, label), stacked from the top of `ren`'s viewport (a side panel).
void add_legend(vtkRenderer* ren, const std::vector<std::pair<Rgb, std::string>>& entries,
                int window_height);

// Small caption at the top left of a viewport ("central section, y = 0").
void add_caption(vtkRenderer* ren, const std::string& text, int window_height);

} // namespace rl::render
