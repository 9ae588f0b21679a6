// The subcommands of `rocklab`. Each lives in its own cmd_*.cpp and adds itself to the CLI11 app;
// a command's callback throws on failure (main prints the message and exits non-zero).
#pragma once

namespace CLI {
class App;
}

namespace rl::cli {
// Thrown by a command that finished but must exit non-zero (it has already said why).
struct ExitCode {
  int code;
};

void register_run(CLI::App& app);    // rocklab run <scenario.toml> --out DIR
void register_bench(CLI::App& app);  // rocklab bench [--quick] [--case NAME]
void register_triaxial(CLI::App& app); // rocklab triaxial <scenario.toml> --out DIR [--envelope]
void register_sweep(CLI::App& app);    // rocklab sweep <study.toml> --out DIR (docs/STUDIES.md)
#ifdef ROCKLAB_HAVE_CALIBRATE
void register_calibrate(CLI::App& app); // rocklab calibrate <calibration.toml> --out DIR
#endif
void register_hydrofrac(CLI::App& app); // rocklab hydrofrac <scenario.toml> --out DIR (ch. III)
void register_anisotropy(CLI::App& app); // rocklab anisotropy <scenario.toml> --out DIR
#ifdef ROCKLAB_HAVE_GEOMETRY
void register_geometry(CLI::App& app);  // rocklab reconstruct ..., rocklab blocks ...
#endif
#ifdef ROCKLAB_HAVE_ROCKFALL
void register_rockfall(CLI::App& app);  // rocklab rockfall <scenario.toml> --out DIR [--table DIR]
#endif
#ifdef ROCKLAB_HAVE_RENDER
void register_render(CLI::App& app);  // rocklab render <run-dir> ...
#endif
} // namespace rl::cli
