// rocklab run <scenario.toml> --out DIR: runs a scenario and writes summary.json, history.csv and
// snapshots (docs/OUTPUTS.md).
#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"
#include "lab/run.hpp"
#include "scenario/scenario.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace rl::cli {

namespace {

struct RunArgs {
  std::string scenario, out;
  int threads = 0;
  bool quiet = false;
};

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << j.dump(2) << "\n";
}

int run_command(const RunArgs& a) {
  namespace fs = std::filesystem;
  Scenario sc = load_scenario(a.scenario); // all input errors surface here, before any work
  if (a.threads > 0) sc.scene.options.threads = a.threads;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out))
    throw std::runtime_error("cannot create output directory " + a.out);
  sc.run.out_dir = a.out;

  Simulation sim(std::move(sc.scene));
  auto probes = make_probes(sc);
  Progress bar(!a.quiet);
  sc.run.progress = [&](const Simulation& s, double f) {
    char st[96];
    std::snprintf(st, sizeof st, "t = %.4g s", s.time());
    bar.update(f, st);
  };
  const RunOutcome o = run(sim, probes, sc.run);
  bar.finish();
  nlohmann::json s = summary(sim, probes, o);
  s["scenario"] = {{"path", fs::absolute(a.scenario).string()}, {"title", sc.title}};
  write_json((fs::path(a.out) / "summary.json").string(), s);
  if (!a.quiet) {
    std::printf("%s: %s after %llu steps (%.3g s simulated, %.2f s wall, %.3g particle-steps/s)\n",
                a.scenario.c_str(), o.status.c_str(), (unsigned long long)o.steps, sim.time(),
                o.wall_seconds, s["particle_steps_per_second"].get<double>());
    std::printf("outputs in %s (summary.json%s%s)\n", fs::absolute(a.out).string().c_str(),
                o.history_rows ? ", history.csv" : "",
                o.snapshots ? ", particles.pvd + snapshots/" : "");
  }
  if (o.status == "failed") {
    std::fprintf(stderr, "rocklab: the run stopped: %s\n", o.error.c_str());
    return 2;
  }
  return 0;
}

} // namespace

void register_run(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario file and write its outputs");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Output directory (created if missing)")->required();
  cmd->add_option("--threads,-j", args->threads, "OpenMP threads (default: all cores)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar or report");
  cmd->callback([args] {
    const int rc = run_command(*args);
    if (rc != 0) throw ExitCode{rc};
  });
}

} // namespace rl::cli
