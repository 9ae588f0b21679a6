// Reading one snapshot's VTK files, with the arrays docs/OUTPUTS.md promises checked by name.
#pragma once

#include <string>
#include <vector>
#include <vtkSmartPointer.h>

class vtkUnstructuredGrid;
class vtkPolyData;
class vtkDataSet;

namespace rl::render {

// snapshots/particles_NNNNNN.vtu. Throws naming the file when it cannot be read or lacks `radius`
// (or any of `required` point arrays).
vtkSmartPointer<vtkUnstructuredGrid> read_particles(const std::string& path,
                                                    const std::vector<std::string>& required = {});
// snapshots/contacts_NNNNNN.vtp: needs cell data normal_force.
vtkSmartPointer<vtkPolyData> read_contacts(const std::string& path);
// snapshots/fluid_NNNNNN.vtp: needs cell data pressure.
vtkSmartPointer<vtkPolyData> read_fluid(const std::string& path);

// Field data TIME of a snapshot; `fallback` when absent.
double snapshot_time(vtkDataSet* data, double fallback);

} // namespace rl::render
