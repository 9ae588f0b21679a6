// Micro-benchmarks of the engine's stages on a random pack (Google Benchmark).
#include "core/simulation.hpp"

#include <benchmark/benchmark.h>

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

} // namespace

BENCHMARK_MAIN();
