// Colours: the continuous map for fields, the fixed categorical colours, display units.
#pragma once

#include <array>
#include <string>
#include <vtkSmartPointer.h>

class vtkLookupTable;

namespace rl::render {

using Rgb = std::array<unsigned char, 3>;

// Categorical colours. Chosen to stay apart under lighting and for colour-blind readers
// (red/blue pairs, orange/teal pairs); tests check for them by hue.
namespace palette {
inline constexpr Rgb tensile_matrix{215, 35, 35};
inline constexpr Rgb shear_matrix{35, 85, 215};
inline constexpr Rgb tensile_joint{245, 150, 0};
inline constexpr Rgb shear_joint{0, 165, 160};
inline constexpr Rgb compression{30, 55, 150};
inline constexpr Rgb tension{220, 40, 40};
inline constexpr Rgb specimen{190, 190, 190};
inline constexpr Rgb wall{120, 120, 130};
inline constexpr Rgb background{255, 255, 255};
inline constexpr Rgb text{20, 20, 20};
} // namespace palette

// Blue→cyan→green→yellow→red over [lo, hi], 256 entries, out-of-range values clamp. The rainbow
// is what the displacement figures of the DEM literature use; it is also ordered in lightness
// enough to read the band structure of a shear zone.
vtkSmartPointer<vtkLookupTable> make_field_lut(double lo, double hi);

// Display unit for a quantity so that the colour-bar numbers stay readable: "m" → "mm" when the
// range is below 0.1 m, "Pa" → "MPa"/"kPa", "N" → "kN"/"MN". Returns the factor to multiply SI
// values with.
struct DisplayUnit {
  std::string unit;
  double factor = 1.0;
};
DisplayUnit display_unit(const std::string& si_unit, double max_abs);

// "12.3 ms", "1.20 s": times for titles.
std::string format_time(double seconds);

} // namespace rl::render
