// Speed of the SH layer: evaluation of r(theta, phi), the two fits, ray casting, the fills.
// Build: see docs/GEOMETRY.md ("Speed"). Run: ./geometry_bench --benchmark_min_time=0.5
#include "geometry/fill/fill.hpp"
#include "geometry/mesh/import.hpp"
#include "geometry/mesh/repair.hpp"
#include "geometry/reconstruct.hpp"
#include "geometry/sh/fit.hpp"
#include "geometry/sh/quadrature.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace rl::geom;

namespace {
ShModel smooth_model(int L) {
  ShModel s;
  s.degree = L;
  s.a = Eigen::MatrixXd::Zero(sh_count(L), 1);
  s.a(0, 0) = 0.05 * std::sqrt(4 * std::acos(-1.0));
  std::mt19937 rng(1);
  std::normal_distribution<double> N(0, 1);
  for (int n = 1; n <= L; ++n)
    for (int m = -n; m <= n; ++m)
      s.a(sh_index(n, m), 0) = 0.01 * N(rng) / std::pow(n, 1.6);
  return s;
}

const Reconstruction& stone() {
  static const Reconstruction r = [] {
    ReconstructOptions o;
    o.compare = false;
    return reconstruct(std::string(ROCKLAB_SAMPLES_DIR) + "/stones/low_res_AAA.ply", o);
  }();
  return r;
}
} // namespace

// One r(theta, phi) at degree L (per point).
static void BM_ShEvalRadius(benchmark::State& st) {
  const int L = int(st.range(0));
  const ShModel s = smooth_model(L);
  const ShBasis b(L);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::array<double, 3>> pts(4096);
  for (auto& p : pts) {
    const double ct = 2 * U(rng) - 1;
    p = {ct, std::sqrt(1 - ct * ct), 6.283185307 * U(rng)};
  }
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& p = pts[i++ & 4095];
    benchmark::DoNotOptimize(s.radius(b, p[0], p[1], p[2]));
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ShEvalRadius)->Arg(10)->Arg(15)->Arg(20)->Arg(30);

// The same through the repacked evaluator (used by the fills' inside test).
static void BM_ShRadialEvaluator(benchmark::State& st) {
  const int L = int(st.range(0));
  const ShModel s = smooth_model(L);
  const RadialEvaluator ev(L, s.a.data());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::array<double, 3>> pts(4096);
  for (auto& p : pts) {
    const double ct = 2 * U(rng) - 1;
    p = {ct, std::sqrt(1 - ct * ct), 6.283185307 * U(rng)};
  }
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& p = pts[i++ & 4095];
    benchmark::DoNotOptimize(ev(p[0], p[1], p[2]));
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ShRadialEvaluator)->Arg(10)->Arg(15)->Arg(20)->Arg(30);

// Quadrature projection of 72 x 144 = 10,368 samples (no ray casting).
static void BM_QuadratureFit10k(benchmark::State& st) {
  const int L = int(st.range(0));
  const ShModel s = smooth_model(L);
  const ShBasis b(L);
  const SphereGrid g(72, 144);
  std::vector<double> r(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    r[i] = s.radius(b, g.cos_theta(i), g.sin_theta(i), g.phi(i));
  for (auto _ : st)
    benchmark::DoNotOptimize(fit_radial_quadrature(g, r, L).a.data());
}
BENCHMARK(BM_QuadratureFit10k)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);

// Least squares (Eq. 17) on 10,000 scattered points.
static void BM_LeastSquaresFit10k(benchmark::State& st) {
  const int L = int(st.range(0));
  const ShModel s = smooth_model(L);
  const ShBasis b(L);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::vector<Eigen::Vector3d> pts(10000);
  for (auto& p : pts) {
    Eigen::Vector3d u(N(rng), N(rng), N(rng));
    u.normalize();
    p = u * s.radius(b, u.z(), std::sqrt(1 - u.z() * u.z()), std::atan2(u.y(), u.x()));
  }
  for (auto _ : st)
    benchmark::DoNotOptimize(fit_radial_lsq(pts, L).a.data());
}
BENCHMARK(BM_LeastSquaresFit10k)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);

// Ray casting r on the default fitting grid (128 x 256) of the scanned stone.
static void BM_StoneCastRadii(benchmark::State& st) {
  const RayCaster rc(stone().mesh);
  const SphereGrid g(int(st.range(0)), 2 * int(st.range(0)));
  for (auto _ : st)
    benchmark::DoNotOptimize(cast_radii(rc, Eigen::Vector3d::Zero(), g).data());
}
BENCHMARK(BM_StoneCastRadii)->Arg(72)->Arg(128)->Unit(benchmark::kMillisecond);

static void BM_StoneCompactClump(benchmark::State& st) {
  const Body body(stone().model);
  for (auto _ : st)
    benchmark::DoNotOptimize(compact_clump(body, {}).size());
}
BENCHMARK(BM_StoneCompactClump)->Unit(benchmark::kMillisecond);

static void BM_StonePackedFill(benchmark::State& st) {
  const Body body(stone().model);
  for (auto _ : st)
    benchmark::DoNotOptimize(packed_fill(body, {}).size());
}
BENCHMARK(BM_StonePackedFill)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
