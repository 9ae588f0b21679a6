#include "cli/accuracy_study.hpp"

#include "core/simulation.hpp"
#include "lab/run.hpp"
#include "scenario/scenario.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

namespace rl::cli {

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Outcome {
  nlohmann::json summary;
  double cpu;
};

Outcome run_with(Scenario sc, double time_step, double duration) {
  namespace fs = std::filesystem;
  sc.scene.options.time_step = time_step;
  if (duration > 0) sc.run.duration = duration;
  sc.run.history_interval = -1;
  sc.run.snapshot_interval = 0;
  const fs::path out = fs::temp_directory_path() / "rocklab_accuracy";
  fs::create_directories(out);
  sc.run.out_dir = out.string();
  Simulation sim(std::move(sc.scene));
  auto probes = make_probes(sc);
  const double c0 = cpu_now();
  const RunOutcome o = run(sim, probes, sc.run);
  return {summary(sim, probes, o), cpu_now() - c0};
}

} // namespace

nlohmann::json run_accuracy_studies(const std::string& dir, bool quick) {
  nlohmann::json out;
  // 1. Restitution of a damped normal impact vs steps per contact.
  {
    const Scenario sc = load_scenario(dir + "/impact_restitution.toml");
    const double m = sc.scene.particles.mass[0] * sc.scene.particles.mass[1] /
                     (sc.scene.particles.mass[0] + sc.scene.particles.mass[1]);
    const double k = sc.scene.materials[0].kn, z = sc.scene.materials[0].damping_normal;
    const double tc = M_PI / std::sqrt(k / m * (1 - z * z));
    std::printf("\nrestitution (e = 0.5) against steps per contact\n%16s %14s %14s %12s\n",
                "steps/contact", "error e", "error t_c", "cpu s");
    for (double spc : {5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
      const Outcome o = run_with(sc, tc / spc, 0);
      const auto& r = o.summary["results"]["impact"]["relative_error"];
      const double ee = r["restitution"].get<double>(), et = r["contact_duration"].get<double>();
      std::printf("%16.0f %14.3e %14.3e %12.4f\n", spc, ee, et, o.cpu);
      out["restitution_vs_dt"].push_back({{"steps_per_contact", spc},
                                          {"error_restitution", ee},
                                          {"error_contact_duration", et},
                                          {"cpu_seconds", o.cpu}});
    }
  }
  // 2. Energy ledger of an undamped, frictional bounce vs steps per contact.
  {
    const Scenario sc = load_scenario(dir + "/bounce_ledger.toml");
    const double m = sc.scene.particles.mass[0], k = sc.scene.walls[0].contact.kn;
    const double tc = M_PI * std::sqrt(m / k);
    const double duration = quick ? 1.0 : 4.0;
    std::printf("\nenergy ledger closure over %.0f s of bouncing against steps per contact\n%16s "
                "%14s %14s %12s\n",
                duration, "steps/contact", "max closure", "drift", "cpu s");
    for (double spc : {10.0, 25.0, 50.0, 100.0, 200.0}) {
      const Outcome o = run_with(sc, tc / spc, duration);
      const auto& e = o.summary["results"]["energy"];
      const double c = e["max_closure_error"].get<double>(), d = e["drift_over_run"].get<double>();
      std::printf("%16.0f %14.3e %14.3e %12.4f\n", spc, c, d, o.cpu);
      out["ledger_vs_dt"].push_back({{"steps_per_contact", spc},
                                     {"max_closure_error", c},
                                     {"drift", d},
                                     {"cpu_seconds", o.cpu}});
    }
  }
  // 3. Rolling onset vs safety factor of the critical step.
  {
    const Scenario sc = load_scenario(dir + "/rolling_sphere.toml");
    std::printf("\nrolling onset (t = 2 v0 / 7 mu g) against the time step\n%16s %14s %14s %12s\n",
                "safety factor", "error t", "error v", "cpu s");
    Simulation probe_sim(Scenario(sc).scene);
    const double crit = probe_sim.critical_dt();
    for (double sf : {0.8, 0.5, 0.2, 0.1, 0.05, 0.02}) {
      const Outcome o = run_with(sc, sf * crit, 0);
      const auto& r = o.summary["results"]["rolling"]["relative_error"];
      const double et = r["rolling_time"].get<double>(), ev = r["rolling_speed"].get<double>();
      std::printf("%16.2f %14.3e %14.3e %12.4f\n", sf, et, ev, o.cpu);
      out["rolling_vs_dt"].push_back(
          {{"safety_factor", sf}, {"error_time", et}, {"error_speed", ev}, {"cpu_seconds", o.cpu}});
    }
  }
  return out;
}

} // namespace rl::cli
