#include "cli/peer_export.hpp"

#include "core/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rl::cli {

void export_peer_case(const BenchCase& bc, const Simulation& sim, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const Scene& s = sim.scene();
  const Particles& P = sim.particles();
  const std::size_t n = P.size();
  if (s.materials.size() != 1 || !s.meshes.empty() || s.clumps.size() > 0)
    throw std::runtime_error("--export-peers: case '" + bc.name +
                             "' is not one material of free spheres between plane walls");
  // The six box walls as planes lo/hi per axis.
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  int seen = 0;
  for (const Wall& w : s.walls) {
    int ax = -1;
    for (int a = 0; a < 3; ++a)
      if (std::abs(std::abs(w.normal[a]) - 1) < 1e-12) ax = a;
    if (w.shape != WallShape::Plane || ax < 0)
      throw std::runtime_error("--export-peers: wall '" + w.name + "' is not an axis plane");
    (w.normal[ax] > 0 ? lo : hi)[ax] = w.point[ax];
    seen |= 1 << (2 * ax + (w.normal[ax] > 0 ? 0 : 1));
  }
  if (seen != 63) throw std::runtime_error("--export-peers: the case needs the six box walls");
  const Material& m = s.materials[0];
  const Wall& w0 = s.walls[0];
  double rmax = 0, rsum = 0, msum = 0;
  for (std::size_t i = 0; i < n; ++i)
    rmax = std::max(rmax, P.radius[i]), rsum += P.radius[i], msum += P.mass[i];
  const double m_mean = msum / double(n);
  const std::string base = (fs::path(dir) / bc.name).string();
  {
    std::FILE* f = std::fopen((base + ".lammps").c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + base + ".lammps");
    std::fprintf(
        f, "RockLab bench case %s (rocklab bench --export-peers)\n\n%zu atoms\n2 atom types\n\n",
        bc.name.c_str(), n);
    const double margin = 5 * rmax; // the box holds the walls; particles stay between them
    for (int a = 0; a < 3; ++a)
      std::fprintf(f, "%.17g %.17g %clo %chi\n", lo[a] - margin, hi[a] + margin, "xyz"[a],
                   "xyz"[a]);
    std::fprintf(f, "\nAtoms # sphere\n\n");
    for (std::size_t i = 0; i < n; ++i)
      std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * P.radius[i], m.density,
                   P.pos[i].x, P.pos[i].y, P.pos[i].z);
    std::fclose(f);
  }
  {
    std::FILE* f = std::fopen((base + ".spheres").c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + base + ".spheres");
    for (std::size_t i = 0; i < n; ++i)
      std::fprintf(f, "%.17g %.17g %.17g %.17g\n", P.pos[i].x, P.pos[i].y, P.pos[i].z, P.radius[i]);
    std::fclose(f);
  }
  const ContactParams cp = sim.contact_params(0, 0);
  // LAMMPS and LIGGGHTS damp with m_eff * gamma: gamma = c / m_eff = 2 beta sqrt(kn / m_eff), for
  // the mean mass (pairs: m_eff = m / 2; walls: m_eff = m).
  const double gn = 2 * cp.beta_n * std::sqrt(cp.kn / (0.5 * m_mean));
  const double gnw = 2 * w0.contact.beta_n * std::sqrt(w0.contact.kn / m_mean);
  nlohmann::json j = {
      {"case", bc.name},
      {"description", bc.description},
      {"particles", n},
      {"bonds", sim.bonds().size()},
      {"lammps_data", fs::absolute(base + ".lammps").string()},
      {"spheres", fs::absolute(base + ".spheres").string()},
      {"dt", sim.dt()},
      {"skin", sim.skin()},
      {"kn", cp.kn},
      {"kt", cp.ks},
      {"mu", cp.mu},
      {"beta_n", cp.beta_n},
      {"restitution", std::exp(-M_PI * cp.beta_n / std::sqrt(1 - cp.beta_n * cp.beta_n))},
      {"gamma_n", gn},
      {"gamma_n_wall", gnw},
      {"wall_kn", w0.contact.kn},
      {"wall_kt", w0.contact.ks},
      {"wall_mu", w0.contact.mu},
      {"density", m.density},
      {"mean_radius", rsum / double(n)},
      {"mean_mass", m_mean},
      {"g", -s.options.gravity.z},
      {"walls",
       {{"xlo", lo[0]},
        {"xhi", hi[0]},
        {"ylo", lo[1]},
        {"yhi", hi[1]},
        {"zlo", lo[2]},
        {"zhi", hi[2]}}},
      {"warmup_steps", bc.warmup_steps},
      {"steps", bc.steps}};
  std::ofstream(base + ".json") << j.dump(2) << "\n";
}

} // namespace rl::cli
