// Micro-benchmarks of the engine's stages on a random pack (Google Benchmark), and the fluid
// network's cost per step on a 2D bonded disc plate (fluid off / on).
#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"
#include "fluid/fluid_network.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

rl::Scene random_pack(std::size_t n) {
  rl::Scene s;
  rl::Material m;
  m.name = "grain";
  s.materials.push_back(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  const double r = 1e-3, L = std::cbrt(double(n)) * 2.2 * r;
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add({U(rng) * L, U(rng) * L, U(rng) * L}, r * (0.9 + 0.1 * U(rng)), m.density, 0,
                    3);
  s.options.gravity = {};
  s.options.max_overlap_ratio =
      1.0; // random positions overlap: we time, we do not integrate physics
  return s;
}

void BM_NeighbourBuild(benchmark::State& st) {
  rl::Scene s = random_pack(std::size_t(st.range(0)));
  rl::PairCandidates c;
  for (auto _ : st) {
    rl::build_pairs(s.particles.pos, s.particles.radius, 1e-4, 3, c);
    benchmark::DoNotOptimize(c.i.data());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_NeighbourBuild)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_Step(benchmark::State& st) {
  rl::Scene s = random_pack(std::size_t(st.range(0)));
  s.options.time_step = 1e-9;
  rl::Simulation sim(std::move(s));
  for (auto _ : st)
    sim.step();
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_Step)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);

// A 2D plate of ~10,000 free discs (radius 1.33 mm x 0.97-1, seeded) on a triangular lattice of
// spacing 2.66 mm x (1 + 1e-3), so lattice neighbours do not touch; two lattice pairs in three
// bonded (ch. III new bond, Table III.1 strengths), which gives coordination ~4 and the mixed
// polygons of a packed specimen (about one domain per disc). A 15 mm bore at the centre. With
// `fluid`, the fluid network (Table III.2 fluid, 5 mm impermeable band) injects 1e-5 m^3/s into
// the bore: every pipe is tight, one fluid step per mechanical step (pre-breakdown). The discs
// start with seeded random velocities (<= 1 mm/s) in both cases.
rl::Simulation disc_plate(bool fluid) {
  rl::Scene s;
  s.options.dim = 2;
  s.options.gravity = {};
  s.options.local_damping = 0.7;
  s.options.threads = 1;
  rl::Material m;
  m.name = "rock";
  m.kn = 3.2e10;
  m.ks = 0.67 * 3.2e10;
  s.materials.push_back(m);
  rl::BondParams b;
  b.name = "matrix";
  b.kn = m.kn, b.ks = m.ks;
  b.phi_nt = 6.7e4, b.phi_s = 2.1e5, b.phi_ncr = 4.2e5, b.tan_phi1 = 1.5, b.tan_phi2 = 0.5;
  b.tan_phi_r = 0.5;
  s.bond_groups.push_back(b);
  const double r = 1.33e-3, d = 2 * r * (1 + 1e-3), row = d * std::sqrt(3.0) / 2;
  const int nx = 112, ny = 100;
  const double cx = 0.5 * nx * d, cy = 0.5 * ny * row, bore = 7.5e-3;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<int> site(std::size_t(nx * ny), -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const rl::Vec3 x{(i + 0.5 * (j % 2)) * d, j * row, 0};
      const double ri = r * (1 - 0.03 * U(rng));
      if (std::hypot(x.x - cx, x.y - cy) - ri < bore) continue;
      // Seeded velocities of up to 1 mm/s, the same in both cases: the bonds work in both (a
      // plate at rest would flatter the dry case).
      const rl::Vec3 v{1e-3 * (2 * U(rng) - 1), 1e-3 * (2 * U(rng) - 1), 0};
      site[std::size_t(j * nx + i)] = int(s.particles.add(x, ri, m.density, 0, 2, v));
    }
  rl::Simulation sim(std::move(s));
  const auto model = std::uint8_t(rl::bond_model_index("new_bond"));
  auto link = [&](int a, int c) {
    if (a >= 0 && c >= 0 && U(rng) < 2.0 / 3.0)
      sim.add_bond(std::uint32_t(a), std::uint32_t(c), model, 0);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = site[std::size_t(j * nx + i)];
      if (i + 1 < nx) link(a, site[std::size_t(j * nx + i + 1)]);
      if (j + 1 < ny) {
        const int up = i + (j % 2); // the two neighbours in the next row
        if (up >= 1) link(a, site[std::size_t((j + 1) * nx + up - 1)]);
        if (up < nx) link(a, site[std::size_t((j + 1) * nx + up)]);
      }
    }
  if (fluid) {
    rl::FluidSpec f;
    f.bore = rl::Bore{{cx, cy, 0}, bore};
    f.injection_rate = 1e-5;
    f.impermeable = rl::impermeable_band(sim.particles(), 5e-3);
    sim.start_fluid(f);
  }
  return sim;
}

// Arg 0: fluid off (0) or on (1). Items: particle-steps. Under callgrind the instruction count
// per Simulation::step call is the load-free figure (docs/PERFORMANCE.md, "The fluid network").
void BM_DiscPlateStep(benchmark::State& st) {
  rl::Simulation sim = disc_plate(st.range(0) != 0);
  sim.run_steps(20); // neighbour lists, first rebuild
  for (auto _ : st)
    sim.step();
  st.SetItemsProcessed(st.iterations() * std::int64_t(sim.particles().size()));
  st.counters["domains"] = sim.fluid() ? double(sim.fluid()->domains()) : 0.0;
  st.counters["pipes"] = sim.fluid() ? double(sim.fluid()->flowing_pipes()) : 0.0;
}
BENCHMARK(BM_DiscPlateStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
// A fixed count for callgrind (--benchmark_filter=iterations): 20 + 100 steps per case.
BENCHMARK(BM_DiscPlateStep)->Arg(0)->Arg(1)->Iterations(100)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
