// rocklab triaxial <scenario.toml> --out DIR: builds (or loads) the bonded specimen of a triaxial
// scenario and runs the test; with --envelope, one test per confinement of [test] confinements
// (each in DIR/sigma3_<MPa>/) and a table of peak strength vs sigma_3 (envelope.csv). Outputs in
// docs/TRIAXIAL.md.
#include "cli/commands.hpp"
#include "scenario/triaxial_scenario.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace rl::cli {

namespace {

struct TriaxialArgs {
  std::string scenario, out;
  bool envelope = false, quiet = false;
  double sigma3 = -1;
  int threads = 0;
};

void describe(const Specimen& s, const std::string& where) {
  std::printf("specimen %s: %zu spheres, %zu bonds (coordination %.2f), porosity %.3f, D = %.4g m, "
              "H = %.4g m\n",
              where.c_str(), s.size(), s.bond_i.size(), s.coordination(), s.porosity, s.width(),
              s.height());
}

int triaxial_command(const TriaxialArgs& a) {
  namespace fs = std::filesystem;
  TriaxialScenario sc = load_triaxial_scenario(a.scenario); // input errors before any work
  if (a.threads > 0) sc.test.threads = sc.specimen.threads = a.threads;
  if (a.sigma3 >= 0) {
    sc.test.sigma3 = a.sigma3;
    if (sc.test.path == TriaxialPath::Compression || sc.test.path == TriaxialPath::Uniaxial)
      sc.test.path = a.sigma3 > 0 ? TriaxialPath::Compression : TriaxialPath::Uniaxial;
  }
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out))
    throw std::runtime_error("cannot create output directory " + a.out);
  const Specimen sp = scenario_specimen(sc);
  if (!a.quiet) describe(sp, sc.specimen_file.empty() ? "(generated)" : sc.specimen_file);
  save_specimen(sp, (fs::path(a.out) / "specimen").string());

  std::vector<double> confinements{sc.test.path != TriaxialPath::Uniaxial ? sc.test.sigma3 : 0.0};
  if (a.envelope) {
    if (sc.confinements.empty())
      throw std::runtime_error(a.scenario + ": --envelope needs 'confinements' in [test]");
    confinements = sc.confinements;
  }
  std::ofstream env;
  if (a.envelope) {
    env.open(fs::path(a.out) / "envelope.csv");
    env << "sigma3,peak_q,peak_sigma1,residual_q,young_modulus,poisson_ratio,cracks_tensile,"
           "cracks_shear,tensile_share,reached_post_peak\n";
    if (!a.quiet)
      std::printf("%10s %12s %12s %10s %7s %8s %8s %8s\n", "sigma3/MPa", "peak_q/MPa",
                  "resid_q/MPa", "E/GPa", "nu", "tensile", "shear", "t_share");
  }
  for (double s3 : confinements) {
    TriaxialSpec t = sc.test;
    t.sigma3 = s3;
    if (t.path == TriaxialPath::Compression || t.path == TriaxialPath::Uniaxial)
      t.path = s3 > 0 ? TriaxialPath::Compression : TriaxialPath::Uniaxial;
    std::string dir = a.out;
    if (a.envelope) {
      char name[64];
      std::snprintf(name, sizeof name, "sigma3_%g", s3 / 1e6);
      dir = (fs::path(a.out) / name).string();
      fs::create_directories(dir);
    }
    TriaxialOutcome o = run_triaxial(sp, t, dir);
    o.summary["scenario"] = {{"path", fs::absolute(a.scenario).string()}, {"title", sc.title}};
    o.summary["specimen"] = {{"spheres", sp.size()},
                             {"bonds", sp.bond_i.size()},
                             {"porosity", sp.porosity},
                             {"coordination", sp.coordination()},
                             {"seed", sp.seed},
                             {"diameter", sp.width()},
                             {"height", sp.height()},
                             {"packing_unbalanced", sp.unbalanced},
                             {"max_shrink", sp.max_shrink}};
    std::ofstream(fs::path(dir) / "summary.json") << o.summary.dump(2) << "\n";
    const auto& r = o.summary["triaxial"];
    const double pk = r.value("peak_q", 0.0), res = r.value("residual_q", 0.0);
    const double E = r.value("young_modulus", 0.0), nu = r.value("poisson_ratio", 0.0);
    const auto& c = r["cracks"];
    if (a.envelope) {
      env << s3 << ',' << pk << ',' << r.value("peak_sigma1", 0.0) << ',' << res << ',' << E << ','
          << nu << ',' << c.value("tensile", 0) << ',' << c.value("shear", 0) << ','
          << c.value("tensile_share", 0.0) << ',' << (r.value("reached_post_peak", false) ? 1 : 0)
          << '\n';
      if (!a.quiet)
        std::printf("%10.4g %12.4g %12.4g %10.4g %7.3f %8d %8d %8.3f\n", s3 / 1e6, pk / 1e6,
                    res / 1e6, E / 1e9, nu, c.value("tensile", 0), c.value("shear", 0),
                    c.value("tensile_share", 0.0));
    } else if (!a.quiet) {
      std::printf(
          "sigma3 = %.4g MPa: peak q = %.4g MPa at eps_a = %.4g, residual q = %.4g MPa, E = %.4g "
          "GPa, nu = %.3f, cracks %d tensile / %d shear; outputs in %s\n",
          s3 / 1e6, pk / 1e6, r.value("peak_axial_strain", 0.0), res / 1e6, E / 1e9, nu,
          c.value("tensile", 0), c.value("shear", 0), fs::absolute(dir).string().c_str());
    }
    std::fflush(stdout);
  }
  return 0;
}

} // namespace

void register_triaxial(CLI::App& app) {
  auto args = std::make_shared<TriaxialArgs>();
  CLI::App* cmd =
      app.add_subcommand("triaxial", "Run a triaxial test on a bonded specimen (thesis ch. I)");
  cmd->add_option("scenario", args->scenario, "Triaxial scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Output directory (created if missing)")->required();
  cmd->add_flag("--envelope", args->envelope,
                "One test per [test] confinements; writes envelope.csv");
  cmd->add_option("--sigma3", args->sigma3, "Override the confining stress, Pa (0: uniaxial)");
  cmd->add_option("--threads,-j", args->threads, "OpenMP threads (default: all cores)");
  cmd->add_flag("--quiet,-q", args->quiet, "No report");
  cmd->callback([args] {
    const int rc = triaxial_command(*args);
    if (rc != 0) throw ExitCode{rc};
  });
}

} // namespace rl::cli
