#pragma once
// The quantities the view can colour particles by, and how each is derived from a snapshot.

#include <array>
#include <string>

class vtkUnstructuredGrid;

namespace rocklab::gui {

struct Field {
  const char* label;     // shown in the combo box and on the colour bar
  const char* source;    // point array in the VTU (docs/OUTPUTS.md)
  const char* colour_by; // scalar array the mapper colours by (added by add_colour_arrays)
  const char* unit;
};

// Vector fields are shown as magnitudes: a colour can only carry one number.
inline constexpr std::array<Field, 4> kFields{{
    {"Displacement magnitude", "displacement", "displacement_magnitude", "m"},
    {"Velocity magnitude", "velocity", "velocity_magnitude", "m/s"},
    {"Force magnitude", "force", "force_magnitude", "N"},
    {"Coordination", "coordination", "coordination", "contacts"},
}};

// Adds the `colour_by` scalar array of every field whose source array is present. Returns the
// label of the first field whose source array is missing, empty if all are there.
std::string add_colour_arrays(vtkUnstructuredGrid& grid);

struct Range {
  double min = 0.0;
  double max = 0.0;
  bool empty = true;
  void include(double lo, double hi);
};

} // namespace rocklab::gui
