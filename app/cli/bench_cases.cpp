#include "cli/bench_cases.hpp"

#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"
#include "fluid/fluid_spec.hpp"
#include "lab/bedding.hpp"
#include "lab/injection.hpp"
#include "lab/lab_walls.hpp"
#include "lab/specimen.hpp"
#include "lab/triaxial.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_map>

namespace rl::cli {

BenchCase granular_dense(std::size_t n, bool quick) {
  BenchCase b;
  b.name = "granular-dense-" + std::to_string(n / 1000) + "k";
  b.description = " frictional spheres, confined compressed cubic pack (coordination 6), linear "
                  "contacts, box walls, gravity"; // prefixed with the count below
  Scene& s = b.scene;
  Material m;
  m.name = "grain";
  m.density = 2650;
  m.kn = 1e7;
  m.ks = 5e6;
  m.friction = 0.5;
  m.damping_normal = 0.05;
  s.materials.push_back(m);
  s.options.safety_factor = 0.3;
  s.options.energy = false; // the bench reads no ledger (the *-ledger cases do)
  // A confined, compressed simple-cubic pack: every lattice neighbour overlaps by ~1e-4 of the
  // diameter (radii scattered by +-2e-5, less than the overlap, so every contact stays closed):
  // coordination 6 inside, as in a dense random pack, the pack at rest under gravity.
  const double r = 1e-3, eps = 1e-4;
  const double d = 2 * r * (1 - eps);
  // Complete layers only, side x side x layers (within 2% of n: 4,913, 19,683, 79,507, 319,056):
  // an incomplete top layer leaves the pack unconfined at the top, and it then springs apart
  // (the 5k case kept 344 touching contacts of ~14,000 after 8,000 steps), so the contacts per
  // particle, and with them the cost, would differ between the sizes.
  const long side = std::lround(std::cbrt(double(n)));
  const long layers = std::max(1L, std::lround(double(n) / double(side * side)));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  s.particles.reserve(std::size_t(side * side * layers));
  for (long z = 0; z < layers; ++z)
    for (long y = 0; y < side; ++y)
      for (long x = 0; x < side; ++x)
        s.particles.add({x * d + r, y * d + r, z * d + r}, r * (1 + 2e-5 * U(rng)), m.density, 0,
                        3);
  const double extent[3] = {(side - 1) * d + 2 * r, (side - 1) * d + 2 * r,
                            (layers - 1) * d + 2 * r}; // of the pack, per axis
  for (int ax = 0; ax < 3; ++ax)
    for (int hi = 0; hi < 2; ++hi) {
      Wall w;
      w.name = std::string("box_") + "xyz"[ax] + (hi ? "max" : "min");
      w.point = {};
      w.point[ax] = hi ? extent[ax] - eps * r : eps * r; // the outer grains touch the walls too
      w.normal = {};
      w.normal[ax] = hi ? -1 : 1;
      w.area = extent[(ax + 1) % 3] * extent[(ax + 2) % 3];
      w.contact.kn = 1e7;
      w.contact.ks = 5e6;
      w.contact.mu = 0.5;
      w.contact.beta_n = 0.05;
      s.walls.push_back(w);
    }
  b.description = std::to_string(s.particles.size()) + b.description;
  b.warmup_steps = quick ? 50 : 200;
  // Full runs: about 40 M particle-steps per case (20k: 2,000 steps, as in the baseline; 320k:
  // 200), so that every size costs about the same and the per-particle-step figure compares.
  b.steps = quick ? 300 : std::max<std::uint64_t>(200, 40'000'000 / n);
  return b;
}

BenchCase bonded(std::size_t n, bool quick) {
  // The dense cubic pack of granular_dense with every lattice neighbour pair bonded by the new bond
  // model (ch. I, Table 1 frictions, strengths scaled to the 1 mm grains), compressed by the top
  // wall: the bond stage dominates, as in a triaxial test.
  BenchCase b = granular_dense(n, quick);
  b.name = "bonded-" + std::to_string(n / 1000) + "k";
  b.description =
      std::to_string(b.scene.particles.size()) +
      " spheres, cubic pack, all lattice neighbours bonded (new_bond), top wall compressing";
  Scene& s = b.scene;
  s.options.gravity = {};
  s.options.local_damping = 0.7;
  BondParams g;
  g.name = "matrix";
  g.kn = 1e7;
  g.ks = 1e7;
  g.phi_nt = 5.0; // N
  g.phi_s = 14.0;
  g.tan_phi1 = 0.27;
  g.tan_phi2 = 1.7;
  g.phi_ncr = 33.0;
  g.tan_phi_r = 0.3;
  s.bond_groups.push_back(g);
  const auto& P = s.particles;
  const double r = 1e-3, cell = 2.2 * r;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  auto key = [cell](const Vec3& x, int dx, int dy, int dz) {
    return (std::int64_t(std::floor(x.x / cell)) + dx) +
           (std::int64_t(std::floor(x.y / cell)) + dy) * 4096 +
           (std::int64_t(std::floor(x.z / cell)) + dz) * 4096 * 4096;
  };
  for (std::uint32_t i = 0; i < P.size(); ++i)
    grid[key(P.pos[i], 0, 0, 0)].push_back(i);
  const auto model = std::uint8_t(bond_model_index("new_bond"));
  for (std::uint32_t i = 0; i < P.size(); ++i)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(P.pos[i], dx, dy, dz));
          if (it == grid.end()) continue;
          for (auto j : it->second) {
            if (j <= i) continue;
            const double gap = norm(P.pos[j] - P.pos[i]) - P.radius[i] - P.radius[j];
            if (gap > 1e-3 * r) continue;
            BondList& B = s.bonds;
            B.i.push_back(i);
            B.j.push_back(j);
            B.model.push_back(model);
            B.group.push_back(0);
            B.family.push_back(BondFamily::Matrix);
            B.intact.push_back(1);
            BondState st;
            st.aux[0] = std::max(gap, 0.0);
            B.state.push_back(st);
          }
        }
  for (auto& w : s.walls)
    if (w.name == "box_zmax") w.velocity = {0, 0, -0.01}; // m/s: ~1e-7 strain per step
  return b;
}

BenchCase granular_asleep(std::size_t n, bool quick) {
  // granular-dense-N brought to rest (PFC local damping 0.7: quiet within ~500 steps) with
  // deactivation on: after the warm-up every island is asleep and a step costs only the checks.
  // Compare with granular-dense-N: what skipping a resting body saves (engine/core/deactivation).
  BenchCase b = granular_dense(n, quick);
  b.name = "granular-asleep-" + std::to_string(n / 1000) + "k";
  b.description = std::to_string(b.scene.particles.size()) +
                  " spheres, the granular-dense pack at rest (local damping 0.7), sleeping on";
  b.scene.options.local_damping = 0.7;
  b.scene.options.sleep_speed = 1e-4; // m/s: 0.1 grain diameter per s
  b.scene.options.sleep_time = 3e-5;  // s: about 260 steps
  b.warmup_steps = 1500;              // settles (max |v| < 1e-8 m/s by step 1,500) and sleeps
  b.steps = quick ? 300 : 2000;
  return b;
}

BenchCase granular_flow(std::size_t n, bool quick) {
  // A random polydisperse pack that moves: the neighbour search and the list rebuilds count.
  // Radii uniform in [0.8, 1.2] mm, centres on a jittered cubic lattice of 2.5 mm (no overlaps at
  // the start, solid fraction ~0.28), the column falling at 6 m/s onto the floor of the same
  // six-wall box as granular-dense (room above), each grain with a random velocity of up to 1 m/s
  // on top: a compaction front runs up the column while its top still falls and the grains
  // collide, so the lists are rebuilt every few tens of steps. Contact law, walls and gravity as in
  // granular-dense (k_n 1e7, k_s 5e6 N/m, mu 0.5, beta_n 0.05).
  BenchCase b = granular_dense(n, quick);
  b.name = "granular-flow-" + std::to_string(n / 1000) + "k";
  Scene& s = b.scene;
  const Material m = s.materials[0];
  s.particles = Particles{};
  const double r = 1e-3, a = 2.5e-3;
  const long side = std::lround(std::cbrt(double(n)));
  const long layers = std::max(1L, std::lround(double(n) / double(side * side)));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  s.particles.reserve(std::size_t(side * side * layers));
  for (long z = 0; z < layers; ++z)
    for (long y = 0; y < side; ++y)
      for (long x = 0; x < side; ++x) {
        const double ri = r * (1 + 0.2 * U(rng));
        const double jit = 0.5 * (a - 2 * 1.2 * r); // keeps every pair apart
        const Vec3 c{(x + 0.5) * a + jit * U(rng), (y + 0.5) * a + jit * U(rng),
                     (z + 0.5) * a + jit * U(rng)};
        Vec3 v{U(rng), U(rng), U(rng)};
        if (norm2(v) > 1) v = v / norm(v);
        v.z -= 6.0;
        s.particles.add(c, ri, m.density, 0, 3, v);
      }
  const double extent[3] = {side * a, side * a, 1.25 * layers * a};
  for (auto& w : s.walls) {
    int ax = 0;
    for (int q = 0; q < 3; ++q)
      if (w.normal[q] != 0) ax = q;
    const bool hi = w.normal[ax] < 0;
    w.point = {};
    w.point[ax] = hi ? extent[ax] : 0.0;
    w.area = extent[(ax + 1) % 3] * extent[(ax + 2) % 3];
  }
  b.description = std::to_string(s.particles.size()) +
                  " polydisperse spheres (r 0.8-1.2 mm), a loose random column falling at 6 m/s "
                  "onto the floor of the box: compaction and collisions, lists rebuilt every few "
                  "tens of steps";
  return b;
}

BenchCase fluid_2d(bool fluid, bool quick) {
  BenchCase b;
  b.name = fluid ? "fluid-2d-on" : "fluid-2d-off";
  // A triangular lattice of discs (spacing 2.66 mm: the ch. III mean diameter; radii 0.97-1 x
  // half the spacing, seeded), two lattice bonds in three kept: coordination ~4 and mixed
  // polygons, as a packed specimen has, without the minutes its packing would take. A 15 mm bore
  // at the centre.
  Specimen s;
  s.shape = SpecimenShape::Rectangle;
  const double d = 2.66e-3, row = d * std::sqrt(3.0) / 2;
  const int nx = 112, ny = 100; // 11,200 sites, the bore's taken out
  s.half_x = 0.5 * nx * d;
  s.half_y = 0.5 * ny * row;
  s.z_min = -0.5;
  s.z_max = 0.5;
  s.bore_radius = 7.5e-3;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<int> site(std::size_t(nx * ny), -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec3 x{-s.half_x + (i + 0.5 + 0.5 * (j % 2)) * d - 0.25 * d,
                   -s.half_y + (j + 0.5) * row, 0};
      const double r = 0.5 * d * (1 - 0.03 * U(rng));
      if (norm(x) - r < s.bore_radius) continue;
      site[std::size_t(j * nx + i)] = int(s.pos.size());
      s.pos.push_back(x);
      s.r.push_back(r);
    }
  auto link = [&](int a, int c) {
    if (a < 0 || c < 0 || U(rng) > 2.0 / 3.0) return;
    s.bond_i.push_back(std::uint32_t(std::min(a, c)));
    s.bond_j.push_back(std::uint32_t(std::max(a, c)));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = site[std::size_t(j * nx + i)];
      if (i + 1 < nx) link(a, site[std::size_t(j * nx + i + 1)]);
      if (j + 1 < ny) {
        const int up = i + (j % 2); // the two neighbours in the next row
        if (up - 1 >= 0 && up - 1 < nx) link(a, site[std::size_t((j + 1) * nx + up - 1)]);
        if (up < nx) link(a, site[std::size_t((j + 1) * nx + up)]);
      }
    }
  InjectionSpec inj;
  inj.lab.bond.kn = 3.2e10;
  inj.lab.bond.ks = 0.67 * 3.2e10;
  inj.lab.bond.phi_nt = 6.7e4;
  inj.lab.bond.phi_s = 2.1e5;
  inj.lab.bond.tan_phi1 = 1.5;
  inj.lab.bond.tan_phi2 = 0.5;
  inj.lab.bond.phi_ncr = 4.2e5;
  inj.lab.grain_friction = 0.5;
  inj.lab.sigma3 = 20e6;
  inj.sigma1 = inj.sigma3 = 20e6;
  b.scene = triaxial_scene(s, inj.lab);
  b.description = std::to_string(s.size()) +
                  " discs (2D), jittered triangular lattice, 2/3 of the bonds (new_bond), 15 mm "
                  "bore, four walls servoing 20 MPa" +
                  (fluid ? ", fluid network injecting 1e-5 m^3/s" : ", no fluid");
  b.prepare = [inj](Simulation& sim) { servo_biaxial(sim, inj); };
  if (fluid)
    b.after_warmup = [inj, s](Simulation& sim) {
      FluidSpec f;
      f.bore = Bore{{0, 0, 0}, s.bore_radius};
      f.injection_rate = 1e-5;
      f.impermeable = impermeable_band(sim.particles(), 5e-3);
      sim.start_fluid(f);
    };
  b.warmup_steps = quick ? 500 : 2000;
  b.steps = quick ? 300 : 2000;
  return b;
}

namespace {
constexpr std::size_t kSizes[] = {5000, 20000, 80000, 320000};

// NAME-ledger: the case with the energy ledger on (what the ledger costs; every contact's and
// bond's energy terms computed as a run that records energy computes them).
BenchCase with_ledger(BenchCase b) {
  b.name += "-ledger";
  b.description += "; energy ledger on";
  b.scene.options.energy = true;
  return b;
}

// The bedded-rock specimen of the jointed cases: a cuboid of Table II.2's grains (radii 0.8-1.2
// mm, H = 2 W), compacted once per process (about a minute of setup, not timed).
const Specimen& table_ii2_specimen(std::size_t n) {
  static std::unordered_map<std::size_t, Specimen> cache;
  if (auto it = cache.find(n); it != cache.end()) return it->second;
  SpecimenSpec sp;
  sp.shape = SpecimenShape::Cuboid;
  sp.count = n;
  sp.grades = {{0.8e-3, 0.9e-3, 1.0e-3, 1.1e-3, 1.2e-3}, {1, 1, 1, 1, 1}};
  sp.seed = 12;
  return cache[n] = make_specimen(sp);
}
} // namespace

BenchCase bedded_specimen(std::size_t n, bool quick, bool joints) {
  // The triaxial lab's scene of a Table II.2-like cuboid (new bond, Table II.2 matrix values),
  // with the bedding of ch. II at theta = 45 deg (smooth joints along the patches, 91 orientation
  // groups: lab/bedding.hpp) or without it, the top platen compressing at 1e-7 axial strain per
  // step; strengths as printed, so nothing breaks: the intact stage of a test.
  const Specimen& sp = table_ii2_specimen(n);
  TriaxialSpec t;
  t.bond = table_ii2_matrix();
  BenchCase b;
  b.scene = triaxial_scene(sp, t);
  b.name = (joints ? "jointed-" : "bonded-specimen-") + std::to_string(n / 1000) + "k";
  std::string what = " spheres, Table II.2 cuboid, new_bond";
  if (joints) {
    const BeddingReport r = apply_bedding(b.scene, table_ii2_bedding(45));
    what += " bedded at theta 45 (" + std::to_string(r.joints) + " smooth joints, " +
            std::to_string(r.matrix_groups) + " orientation groups)";
  }
  b.description = std::to_string(sp.size()) + what + ", top platen compressing";
  const double dt = Simulation(Scene(b.scene)).dt();
  b.scene.walls[lab_wall::kTop].velocity = {0, 0, -1e-7 * sp.height() / dt};
  b.warmup_steps = quick ? 50 : 200;
  b.steps = quick ? 300 : 2000;
  b.scene.options.energy = false; // as the other cases: no ledger
  return b;
}

std::vector<std::string> bench_case_names() {
  std::vector<std::string> names;
  for (const char* kind : {"granular-dense-", "bonded-"})
    for (std::size_t n : kSizes)
      names.push_back(kind + std::to_string(n / 1000) + "k");
  names.push_back("granular-asleep-20k");
  names.push_back("granular-flow-20k");
  names.push_back("granular-dense-20k-ledger");
  names.push_back("bonded-20k-ledger");
  names.push_back("fluid-2d-off");
  names.push_back("fluid-2d-on");
  names.push_back("bonded-specimen-20k");
  names.push_back("jointed-20k");
  return names;
}

std::vector<std::string> default_bench_cases(bool quick) {
  if (quick) // under two minutes on the 2-core VM, 1 and 2 threads
    return {"granular-dense-5k", "granular-dense-20k",  "granular-dense-80k",
            "bonded-20k",        "granular-asleep-20k", "granular-flow-20k"};
  return bench_case_names(); // every size, granular and bonded (320k: minutes)
}

BenchCase make_bench_case(const std::string& name, bool quick) {
  if (name == "granular-asleep-20k") return granular_asleep(20000, quick);
  if (name == "granular-flow-20k") return granular_flow(20000, quick);
  if (name == "granular-dense-20k-ledger") return with_ledger(granular_dense(20000, quick));
  if (name == "bonded-20k-ledger") return with_ledger(bonded(20000, quick));

  if (name == "fluid-2d-off" || name == "fluid-2d-on")
    return fluid_2d(name == "fluid-2d-on", quick);
  if (name == "bonded-specimen-20k") return bedded_specimen(20000, quick, false);
  if (name == "jointed-20k") return bedded_specimen(20000, quick, true);
  for (std::size_t n : kSizes) {
    if (name == "granular-dense-" + std::to_string(n / 1000) + "k") return granular_dense(n, quick);
    if (name == "bonded-" + std::to_string(n / 1000) + "k") return bonded(n, quick);
  }
  std::string known;
  for (const auto& n : bench_case_names())
    known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error("unknown bench case '" + name + "' (known: " + known + ")");
}

} // namespace rl::cli
