// What render/ reads from a run directory (format: docs/OUTPUTS.md, "Render notes" there).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/io/csv.hpp"

namespace rl::render {

using Vec3 = std::array<double, 3>;

// One entry of particles.pvd.
struct SnapshotEntry {
  double time = 0.0;
  std::string vtu;      // absolute path of snapshots/particles_NNNNNN.vtu
  std::string contacts; // snapshots/contacts_NNNNNN.vtp (may not exist)
  std::string fluid;    // snapshots/fluid_NNNNNN.vtp (may not exist)
};

// Wall geometry from summary.json "walls" (shape defined in OUTPUTS.md "Render notes").
struct Wall {
  enum class Type { Plane, Rectangle, Cylinder, Disk };
  Type type = Type::Plane;
  std::string name;
  Vec3 point{};
  Vec3 normal{0, 0, 1};
  Vec3 axis{0, 0, 1};
  Vec3 u{1, 0, 0}, v{0, 1, 0};
  double radius = 0.0, half_length = 0.0;
  std::array<double, 2> half_extent{0, 0};
};

struct Borehole {
  Vec3 center{};
  double radius = 0.0;
};

struct RunSummary {
  std::string scenario_type; // "" when summary.json does not say
  std::vector<Wall> walls;
  std::optional<Borehole> borehole;
};

struct Crack {
  double time = 0.0;
  Vec3 x{}, n{};
  double radius = 0.0;
  bool shear = false; // else tensile
  bool joint = false; // else matrix
};

// Snapshots listed in <dir>/particles.pvd, sorted by time. Throws naming the file if missing or
// malformed.
std::vector<SnapshotEntry> read_pvd(const std::string& pvd_path);
// Companion contact/fluid file names for a particle snapshot path.
SnapshotEntry companions_of(const std::string& vtu_path, double time);

// summary.json; a missing file gives an empty summary (walls are optional decoration), a
// malformed one throws naming the file and field.
RunSummary read_summary(const std::string& path);

// cracks.csv; missing file → no cracks. Bad rows throw naming file, line and column.
std::vector<Crack> read_cracks(const std::string& path);

} // namespace rl::render
