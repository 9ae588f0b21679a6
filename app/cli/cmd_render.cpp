// rocklab render <run-dir> --field displacement|cracks|pressure|forces [--video] [--fps N]
//                [--size WxH] [--out DIR]: pictures, video, plots and ParaView extras of a run
// (docs/RENDER.md). Off-screen through OSMesa when there is no display.
#include "cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/anisotropy_figures.hpp"
#include "render/series.hpp"

namespace rl::cli {
namespace {

struct RenderArgs {
  std::string run_dir, field = "displacement", component = "mag", size = "1280x720", out,
                       camera = "auto", backend = "auto", title, array;
  std::vector<double> range;
  bool video = false, no_section = false, no_plots = false, no_export = false, no_walls = false,
       quiet = false;
  int fps = 10, every = 1, reference = -1;
};

void parse_size(const std::string& s, int& w, int& h) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(s);
    std::size_t used = 0;
    w = std::stoi(s.substr(0, x), &used);
    if (used != x) throw std::invalid_argument(s);
    const std::string hs = s.substr(x + 1);
    h = std::stoi(hs, &used);
    if (used != hs.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    throw std::runtime_error("--size '" + s + "': expected WIDTHxHEIGHT, e.g. 1280x720");
  }
}

void render_command(const RenderArgs& a) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(a.run_dir))
    throw std::runtime_error(a.run_dir + ": not a directory (expected a run directory)");
  if (render::is_anisotropy_sweep(a.run_dir)) { // `rocklab anisotropy --out DIR`: its figures
    render::AnisotropyFigureOptions fo;
    parse_size(a.size, fo.width, fo.height);
    fo.backend = render::parse_backend(a.backend);
    const auto figs = render::anisotropy_figures(a.run_dir, fo);
    if (!a.quiet)
      std::printf("%zu anisotropy figures in %s/figures\n", figs.size(), a.run_dir.c_str());
    return;
  }
  render::SeriesOptions so;
  so.frame.field = render::parse_field(a.field);
  so.frame.component = render::parse_component(a.component);
  so.frame.array = a.array;
  parse_size(a.size, so.frame.width, so.frame.height);
  so.frame.camera = render::parse_camera(a.camera);
  so.frame.backend = render::parse_backend(a.backend);
  so.frame.section = !a.no_section;
  so.frame.walls = !a.no_walls;
  so.frame.title = a.title;
  if (!a.range.empty()) {
    if (a.range.size() != 2 || !(a.range[1] > a.range[0]))
      throw std::runtime_error("--range: expected two numbers LO HI with LO < HI (SI units)");
    so.frame.range = std::make_pair(a.range[0], a.range[1]);
  }
  so.out_dir = a.out;
  so.video = a.video;
  so.video_options.fps = a.fps;
  so.plots = !a.no_plots;
  so.export_vtk = !a.no_export;
  so.every = a.every;
  so.reference_index = a.reference;
  const render::SeriesResult r = render::render_series(a.run_dir, so);
  if (a.quiet) return;
  const std::string out = a.out.empty() ? a.run_dir + "/render" : a.out;
  std::printf("%zu %s frames (%.3g s per frame) in %s\n", r.frames.size(), a.field.c_str(),
              r.mean_frame_seconds, out.c_str());
  if (so.frame.field != render::Field::Cracks)
    std::printf("colour range %.6g .. %.6g (SI)\n", r.range.first, r.range.second);
  if (!r.video.empty()) std::printf("video %s\n", r.video.c_str());
  for (const auto& p : r.plots)
    std::printf("plot %s\n", p.c_str());
  if (!r.exported.cracks_pvd.empty()) std::printf("ParaView %s\n", r.exported.cracks_pvd.c_str());
  if (!r.exported.walls_vtp.empty()) std::printf("ParaView %s\n", r.exported.walls_vtp.c_str());
}

} // namespace

void register_render(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a run directory: PNG frames, MP4 video, plots, ParaView files");
  cmd->add_option("run-dir", a->run_dir, "Run directory written by `rocklab run`")->required();
  cmd->add_option("--field,-f", a->field, "displacement | cracks | pressure | forces | array")
      ->capture_default_str();
  cmd->add_option("--array", a->array,
                  "array: the scalar point array to colour by (e.g. f_coe in an anisotropy test)");
  cmd->add_option("--component", a->component, "displacement: mag | x | y | z")
      ->capture_default_str();
  cmd->add_flag("--video", a->video, "Also encode <field>.mp4 (H.264) from the frames");
  cmd->add_option("--fps", a->fps, "Video frame rate")->capture_default_str();
  cmd->add_option("--size", a->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--out,-o", a->out, "Output directory (default <run-dir>/render)");
  cmd->add_option("--camera", a->camera, "auto | iso | front | side | top")->capture_default_str();
  cmd->add_option("--range", a->range,
                  "Fixed colour range LO HI in SI units (default: over the series)")
      ->expected(2);
  cmd->add_option("--every", a->every, "Render every N-th snapshot")->capture_default_str();
  cmd->add_option("--reference", a->reference,
                  "Displacement relative to snapshot index K (a strain interval)");
  cmd->add_option("--title", a->title, "Title prefix (default: the run directory's name)");
  cmd->add_option("--backend", a->backend, "auto | osmesa | glx")->capture_default_str();
  cmd->add_flag("--no-section", a->no_section, "Displacement: no central section view");
  cmd->add_flag("--no-walls", a->no_walls, "Do not draw walls");
  cmd->add_flag("--no-plots", a->no_plots, "Do not plot history.csv");
  cmd->add_flag("--no-export", a->no_export, "Do not write cracks.pvd / walls.vtp");
  cmd->add_flag("--quiet,-q", a->quiet, "No report");
  cmd->callback([a] { render_command(*a); });
}

} // namespace rl::cli
