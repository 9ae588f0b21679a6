// Run directories written the way docs/OUTPUTS.md specifies, for the render tests (the engine
// is not a dependency of render/). Uses VTK's own XML writers: raw appended data, UInt64 headers.
#pragma once

#include <string>
#include <vector>

namespace rl::render::test {

struct FixtureOptions {
  int target_particles = 2000; // about this many (lattice inside the specimen)
  bool two_d = false;          // 2D: a square plate in z = 0; else a cylinder, axis z
  int snapshots = 3;
  double radius = 1e-3;             // m
  double axial_displacement = 2e-4; // m, |u_z| at the top in the last snapshot
  bool cracks = true;
  bool tensile_only = false; // every crack tensile (else alternating tensile/shear)
  bool shear_only = false;
  bool contacts = true;
  bool tension_contacts = false; // half the contacts in tension (else all compression)
  bool fluid = false;            // fluid VTP per snapshot (2D)
  bool walls = true;
  bool history = true;
  // 3D: instead of the linear field, the upper block slides along an inclined band through the
  // centre (the post-peak shear band of a triaxial test), smoothed over a few particle sizes.
  bool shear_band = false;
};

struct Fixture {
  std::string dir;
  std::vector<std::string> vtu; // snapshot files in order
  std::vector<double> times;
  std::size_t particles = 0;
  std::size_t cracks = 0;
  double height = 0.0, width = 0.0; // specimen extent (z, x) in m
};

// Fresh directory under the test temp dir (removed first if present).
Fixture write_fixture(const std::string& name, const FixtureOptions& opt);

// A unique scratch directory for a test.
std::string scratch_dir(const std::string& name);

} // namespace rl::render::test
