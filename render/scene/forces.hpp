// Contact-force chains: lines between particle centres drawn as shaded tubes whose width grows
// with |normal force|; compression and tension in two colours.
#pragma once

#include <cstddef>

class vtkPolyData;
class vtkRenderer;

namespace rl::render {

struct ForceChainStats {
  std::size_t compression = 0, tension = 0; // contacts drawn
  double max_abs = 0.0;                     // N, over all contacts of the snapshot
};

// Contacts with |normal_force| at or above `min_fraction` × the snapshot's largest are drawn;
// widths go from 1 to `max_width_px` pixels linearly in |F| / force_scale (force_scale <= 0: the
// snapshot's max), so a fixed scale keeps widths comparable across a series.
ForceChainStats add_force_chains(vtkRenderer* ren, vtkPolyData* contacts, double force_scale,
                                 double min_fraction = 0.02, double max_width_px = 9.0);

// Largest |normal_force| in a contact snapshot.
double max_abs_normal_force(vtkPolyData* contacts);

} // namespace rl::render
