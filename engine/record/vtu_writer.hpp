// ParaView snapshots (docs/OUTPUTS.md): particles as a VTK XML UnstructuredGrid of vertices,
// contact-force chains as PolyData lines, and the .pvd collection that lists them in time.
// Written directly (raw appended binary) so that the engine needs no VTK.
#pragma once

#include <string>
#include <vector>

namespace rl {

class Simulation;

void write_particles_vtu(const std::string& path, const Simulation& sim);
void write_contacts_vtp(const std::string& path, const Simulation& sim);

class PvdWriter {
public:
  explicit PvdWriter(std::string path) : path_(std::move(path)) {}
  // Adds a dataset (path relative to the .pvd) and rewrites the collection file, so that it is
  // valid after every snapshot.
  void add(double time, const std::string& relative_file);

private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

} // namespace rl
