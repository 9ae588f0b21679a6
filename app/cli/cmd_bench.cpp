// rocklab bench: particle-steps per second of named cases for 1 and 2 threads, the cost of each
// stage, and a check that both thread counts give bit-identical states. Writes bench.json and
// compares with a committed baseline (a drop of more than 10% is flagged).
#include "cli/accuracy_study.hpp"
#include "cli/bench_cases.hpp"
#include "cli/commands.hpp"
#include "core/simulation.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

namespace rl::cli {

namespace {

struct BenchArgs {
  bool quick = false;
  std::vector<std::string> cases;
  std::string out = "bench.json";
  std::string baseline;
  int max_threads = 2;
  bool accuracy = false;
  std::string samples = ROCKLAB_SAMPLES_DIR;
};

std::uint64_t state_hash(const Simulation& sim) { // FNV-1a over positions and velocities
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k)
      h = (h ^ c[k]) * 1099511628211ull;
  };
  const auto& P = sim.particles();
  mix(P.pos.data(), P.pos.size() * sizeof(Vec3));
  mix(P.vel.data(), P.vel.size() * sizeof(Vec3));
  mix(P.omega.data(), P.omega.size() * sizeof(Vec3));
  return h;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

int bench_command(const BenchArgs& a) {
  std::vector<std::string> cases = a.cases;
  if (cases.empty() && !a.accuracy) cases = {"granular-dense-20k"};
  nlohmann::json out;
  out["machine"] = {{"cpu", cpu_model()}, {"cores", std::thread::hardware_concurrency()}};
  out["quick"] = a.quick;
  nlohmann::json baseline;
  if (!a.baseline.empty()) {
    std::ifstream f(a.baseline);
    if (!f) throw std::runtime_error("cannot read baseline " + a.baseline);
    f >> baseline;
  }
  std::printf("%-22s %7s %8s %14s %14s %8s %8s %8s %8s %8s  %s\n", "case", "threads", "steps",
              "part-steps/s", "per-cpu-s", "search", "contact", "bonds", "walls", "integr",
              "identical");
  bool regression = false;
  for (const auto& name : cases) {
    std::uint64_t ref_hash = 0;
    for (int t = 1; t <= a.max_threads; ++t) {
      BenchCase bc = make_bench_case(name, a.quick);
      bc.scene.options.threads = t;
      omp_set_num_threads(t);
      Simulation sim(std::move(bc.scene));
      sim.run_steps(bc.warmup_steps);
      const StageTimes before = sim.stage_times();
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = process_cpu_seconds();
      sim.run_steps(bc.steps);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = process_cpu_seconds() - c0;
      StageTimes st = sim.stage_times();
      st.search -= before.search, st.contacts -= before.contacts, st.bonds -= before.bonds,
          st.walls -= before.walls, st.integrate -= before.integrate;
      const double pss = double(sim.particles().size()) * double(bc.steps) / wall;
      // Per core of CPU time actually used: meaningful on a shared, noisy machine.
      const double pss_cpu = double(sim.particles().size()) * double(bc.steps) / cpu;
      const std::uint64_t h = state_hash(sim);
      if (t == 1) ref_hash = h;
      const bool same = h == ref_hash;
      std::printf("%-22s %7d %8llu %14.4g %14.4g %7.1f%% %7.1f%% %7.1f%% %7.1f%% %7.1f%%  %s\n",
                  name.c_str(), t, (unsigned long long)bc.steps, pss, pss_cpu,
                  100 * st.search / wall, 100 * st.contacts / wall, 100 * st.bonds / wall,
                  100 * st.walls / wall, 100 * st.integrate / wall, same ? "yes" : "NO");
      nlohmann::json r = {{"case", name},
                          {"description", bc.description},
                          {"threads", t},
                          {"particles", sim.particles().size()},
                          {"steps", bc.steps},
                          {"wall_seconds", wall},
                          {"particle_steps_per_second", pss},
                          {"particle_steps_per_cpu_second", pss_cpu},
                          {"cpu_seconds", cpu},
                          {"touching_contacts", sim.touching_contacts()},
                          {"neighbour_rebuilds", sim.rebuilds()},
                          {"time_step", sim.dt()},
                          {"stage_seconds",
                           {{"search", st.search},
                            {"contacts", st.contacts},
                            {"bonds", st.bonds},
                            {"walls", st.walls},
                            {"integrate", st.integrate}}},
                          {"state_hash", h},
                          {"identical_to_1_thread", same}};
      if (baseline.contains("results")) {
        for (const auto& b : baseline["results"]) {
          if (b["case"] == name && b["threads"] == t && b["quick"] == a.quick) {
            const double ratio = pss / b["particle_steps_per_second"].get<double>();
            r["vs_baseline"] = ratio;
            if (ratio < 0.9) {
              regression = true;
              std::printf("  regression: %.0f%% of the baseline\n", 100 * ratio);
            }
          }
        }
      }
      r["quick"] = a.quick;
      out["results"].push_back(r);
      if (!same) regression = true;
    }
  }
  if (a.accuracy) out["accuracy"] = run_accuracy_studies(a.samples + "/verify", a.quick);
  std::ofstream f(a.out);
  if (!f) throw std::runtime_error("cannot write " + a.out);
  f << out.dump(2) << "\n";
  std::printf("wrote %s\n", std::filesystem::absolute(a.out).string().c_str());
  return regression ? 3 : 0;
}

} // namespace

void register_bench(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app.add_subcommand("bench", "Benchmark named cases (particle-steps per second, stage costs)");
  cmd->add_flag("--quick", args->quick, "Short runs (under two minutes in all)");
  cmd->add_option(
      "--case", args->cases,
      "Case name (repeatable): granular-dense-20k, granular-dense-5k, granular-dense-80k, bonded-20k");
  cmd->add_option("--out", args->out, "Where to write bench.json");
  cmd->add_option("--baseline", args->baseline, "A bench.json to compare with (flags drops > 10%)");
  cmd->add_option("--max-threads", args->max_threads, "Run with 1..N threads (default 2)");
  cmd->add_flag("--accuracy", args->accuracy,
                "Also run the error-against-time-step studies on samples/verify");
  cmd->add_option("--samples", args->samples, "The samples directory (for --accuracy)");
  cmd->callback([args] {
    const int rc = bench_command(*args);
    if (rc != 0) throw ExitCode{rc};
  });
}

} // namespace rl::cli
