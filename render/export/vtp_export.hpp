// ParaView files next to the engine's particles.pvd: cracks and walls as VTP, with PVD series.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/io/run_dir.hpp"

class vtkPolyData;

namespace rl::render {

// XML PolyData, binary raw appended (same encoding as the engine's snapshots).
void write_vtp(vtkPolyData* pd, const std::string& path);

// ParaView collection: (timestep, file relative to the .pvd) pairs.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& sets);

struct ExportResult {
  std::string cracks_pvd;             // "" when the run has no cracks.csv
  std::vector<std::string> crack_vtp; // one per snapshot, cracks broken up to its time
  std::string walls_vtp;              // "" when summary.json lists no walls
};

// Writes <out>/cracks.pvd + <out>/vtk/cracks_NNNNNN.vtp for each snapshot and <out>/walls.vtp.
ExportResult export_run(const std::string& run_dir, const std::vector<SnapshotEntry>& snapshots,
                        const std::string& out_dir);

} // namespace rl::render
