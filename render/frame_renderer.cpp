#include "render/frame_renderer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnstructuredGrid.h>

#include "render/io/history.hpp"
#include "render/io/run_dir.hpp"
#include "render/io/snapshot.hpp"
#include "render/scene/colour.hpp"
#include "render/scene/cracks.hpp"
#include "render/scene/forces.hpp"
#include "render/scene/overlay.hpp"
#include "render/scene/pressure.hpp"
#include "render/scene/walls.hpp"

namespace fs = std::filesystem;

namespace rl::render {

Field parse_field(const std::string& name) {
  if (name == "displacement") return Field::Displacement;
  if (name == "cracks") return Field::Cracks;
  if (name == "pressure") return Field::Pressure;
  if (name == "forces") return Field::Forces;
  if (name == "array") return Field::Array;
  throw std::runtime_error("field '" + name +
                           "': expected displacement, cracks, pressure, forces or array");
}

const char* field_name(Field f) {
  switch (f) {
  case Field::Displacement:
    return "displacement";
  case Field::Cracks:
    return "cracks";
  case Field::Pressure:
    return "pressure";
  case Field::Forces:
    return "forces";
  case Field::Array:
    return "array";
  }
  return "?";
}

namespace {

// Layout in normalised window coordinates: a title strip on top, the views, a side panel for
// the colour bar or legend.
constexpr double kTitleBottom = 0.92;
constexpr double kBarPanelLeft = 0.86;    // colour bar
constexpr double kLegendPanelLeft = 0.78; // categorical legend: longer labels

struct Viewport {
  double x0, y0, x1, y1;
};

vtkRenderer* add_renderer(vtkRenderWindow* win, const Viewport& v) {
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->SetViewport(v.x0, v.y0, v.x1, v.y1);
  ren->SetBackground(1.0, 1.0, 1.0);
  ren->UseFXAAOff();
  win->AddRenderer(ren);
  return ren; // owned by the window
}

ViewMapping fit_view(vtkRenderer* ren, const Viewport& v, int W, int H, const double bounds[6],
                     CameraPreset preset) {
  ViewMapping m;
  m.width = std::max(1, static_cast<int>(std::lround((v.x1 - v.x0) * W)));
  m.height = std::max(1, static_cast<int>(std::lround((v.y1 - v.y0) * H)));
  m.basis = view_basis(preset);
  m.parallel_scale = fit_camera(ren, bounds, preset, static_cast<double>(m.width) / m.height);
  m.focal = {0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
             0.5 * (bounds[4] + bounds[5])};
  return m;
}

// Moves the actors added since `before` towards the camera by `dist`: overlays in 2D views
// (fluid over particles, cracks over fluid) without z-fighting.
void lift_new_actors(vtkRenderer* ren, int before, const ViewBasis& b, double dist) {
  auto* actors = ren->GetActors();
  int i = 0;
  actors->InitTraversal();
  while (vtkActor* a = actors->GetNextActor()) {
    if (i++ < before) continue;
    a->SetPosition(-b.dir[0] * dist, -b.dir[1] * dist, -b.dir[2] * dist);
  }
}

int actor_count(vtkRenderer* ren) {
  return ren->GetActors()->GetNumberOfItems();
}

std::string file_stamp(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "missing";
  return std::to_string(fs::file_size(path, ec)) + "@" +
         std::to_string(fs::last_write_time(path, ec).time_since_epoch().count());
}

} // namespace

struct FrameRenderer::Impl {
  FrameOptions opt;
  std::unique_ptr<RenderContext> ctx;
  std::string run_dir;
  RunSummary summary;
  std::string summary_stamp, cracks_stamp, history_stamp;
  std::vector<Crack> cracks;
  std::optional<History> history;
  vtkSmartPointer<vtkUnstructuredGrid> reference;
  static constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> box{inf, -inf, inf, -inf, inf, -inf}; // union of the frames' bounds
  std::vector<SnapshotEntry> pvd;
  std::string pvd_stamp;
  double grown_lo = std::numeric_limits<double>::infinity();
  double grown_hi = -std::numeric_limits<double>::infinity();

  // Run files change while a run is writing them: reload when size or mtime changed.
  void load_run_files(const std::string& vtu) {
    std::string dir = opt.run_dir;
    if (dir.empty()) {
      fs::path p = fs::absolute(vtu).parent_path();
      if (p.filename() == "snapshots") p = p.parent_path();
      dir = p.string();
    }
    if (dir != run_dir) {
      run_dir = dir;
      summary_stamp = cracks_stamp = history_stamp = "";
    }
    const std::string s = run_dir + "/summary.json", c = run_dir + "/cracks.csv",
                      h = run_dir + "/history.csv";
    if (auto st = file_stamp(s); st != summary_stamp) {
      summary = read_summary(s);
      summary_stamp = st;
    }
    if (auto st = file_stamp(c); st != cracks_stamp) {
      cracks = read_cracks(c);
      cracks_stamp = st;
    }
    if (auto st = file_stamp(h); st != history_stamp) {
      history = read_history(h);
      history_stamp = st;
    }
  }

  // Time of a snapshot from particles.pvd, for VTU files whose TIME field array cannot be read
  // (VTK's XML reader needs NumberOfTuples on field-data arrays). 0 when not listed.
  double pvd_time(const std::string& vtu) {
    const std::string path = run_dir + "/particles.pvd";
    if (auto st = file_stamp(path); st != pvd_stamp) {
      pvd_stamp = st;
      pvd.clear();
      if (st != "missing") pvd = read_pvd(path);
    }
    const fs::path want = fs::absolute(vtu).lexically_normal();
    for (const auto& e : pvd)
      if (fs::absolute(e.vtu).lexically_normal() == want) return e.time;
    return 0.0;
  }

  std::pair<double, double> range_for(double lo, double hi) {
    if (opt.range) return *opt.range;
    grown_lo = std::min(grown_lo, lo);
    grown_hi = std::max(grown_hi, hi);
    return {grown_lo, grown_hi};
  }

  std::string title_for(double time) const {
    std::string t = opt.title.empty() ? fs::path(run_dir).filename().string() : opt.title;
    if (!t.empty()) t += "  —  ";
    t += "t = " + format_time(time);
    if (history) {
      const std::string s = state_annotation(*history, time);
      if (!s.empty()) t += ",  " + s;
    }
    return t;
  }
};

FrameRenderer::FrameRenderer(FrameOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->opt = std::move(options);
}
FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::set_range(double lo, double hi) {
  impl_->opt.range = std::make_pair(lo, hi);
}
const FrameOptions& FrameRenderer::options() const {
  return impl_->opt;
}
Backend FrameRenderer::backend() const {
  return impl_->ctx ? impl_->ctx->backend() : Backend::Auto;
}

FrameInfo FrameRenderer::render_snapshot(const std::string& vtu, const std::string& png) {
  const auto t_start = std::chrono::steady_clock::now();
  Impl& I = *impl_;
  const FrameOptions& o = I.opt;
  FrameInfo info;

  if (o.field == Field::Array && o.array.empty())
    throw std::runtime_error("field 'array': no point array named (FrameOptions::array, --array)");
  auto grid =
      read_particles(vtu, o.field == Field::Displacement ? std::vector<std::string>{"displacement"}
                          : o.field == Field::Array      ? std::vector<std::string>{o.array}
                                                         : std::vector<std::string>{});
  I.load_run_files(vtu);
  info.time = snapshot_time(grid, std::nan(""));
  if (std::isnan(info.time)) info.time = I.pvd_time(vtu);
  info.particles = static_cast<std::size_t>(grid->GetNumberOfPoints());
  const auto t_read = std::chrono::steady_clock::now();
  const SnapshotEntry files = companions_of(vtu, info.time);

  SphereSet spheres = spheres_of(grid);
  double max_r = 0.0;
  for (double r : spheres.r)
    max_r = std::max(max_r, r);
  double bounds[6] = {0, 1, 0, 1, 0, 1};
  if (info.particles > 0) {
    grid->GetBounds(bounds);
  }
  const double extent = std::max({bounds[1] - bounds[0], bounds[3] - bounds[2], 1e-300});
  const bool two_d = (bounds[5] - bounds[4]) <= 1e-9 * extent;
  for (int k = 0; k < 3; ++k) {
    bounds[2 * k] -= max_r;
    bounds[2 * k + 1] += max_r;
  }
  // The camera box: fixed (FrameOptions::bounds, a series sets it) or the union of the frames so
  // far, so that the camera does not jump from frame to frame.
  double box[6];
  if (o.bounds) {
    std::copy(o.bounds->begin(), o.bounds->end(), box);
  } else {
    const auto cb = camera_box(spheres);
    for (int k = 0; k < 3; ++k) {
      I.box[2 * k] = std::min(I.box[2 * k], cb[2 * k]);
      I.box[2 * k + 1] = std::max(I.box[2 * k + 1], cb[2 * k + 1]);
    }
    std::copy(I.box.begin(), I.box.end(), box);
  }
  double view_bounds[6];
  std::copy(box, box + 6, view_bounds);
  if (o.walls && !two_d) grow_bounds_by_walls(I.summary.walls, view_bounds);

  if (!I.ctx) I.ctx = std::make_unique<RenderContext>(o.width, o.height, o.backend);
  I.ctx->resize(o.width, o.height);
  vtkRenderWindow* win = I.ctx->window();
  {
    // Fresh renderers per frame; the window keeps its shader cache across frames.
    auto* rens = win->GetRenderers();
    while (rens->GetNumberOfItems() > 0)
      win->RemoveRenderer(rens->GetFirstRenderer());
  }
  const int W = o.width, H = o.height;
  vtkRenderer* title_ren = add_renderer(win, {0.0, kTitleBottom, 1.0, 1.0});
  const bool legend = o.field == Field::Cracks || o.field == Field::Forces;
  const double kPanelLeft = legend ? kLegendPanelLeft : kBarPanelLeft;
  vtkRenderer* panel = add_renderer(win, {kPanelLeft, 0.0, 1.0, kTitleBottom});
  const CameraPreset main_cam = resolve_camera(o.camera, two_d);
  std::string what;

  switch (o.field) {
  case Field::Array:
  case Field::Displacement: {
    const bool disp = o.field == Field::Displacement;
    vtkSmartPointer<vtkUnstructuredGrid> ref;
    if (disp && !o.reference_vtu.empty()) {
      if (!I.reference) I.reference = read_particles(o.reference_vtu, {"id", "displacement"});
      ref = I.reference;
    }
    const auto values =
        disp ? displacement_values(grid, o.component, ref, vtu) : point_values(grid, o.array, vtu);
    double lo = 0.0, hi = 0.0;
    if (!values.empty()) {
      const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
      lo = *mn;
      hi = *mx;
    }
    if (!disp || o.component == Component::Magnitude) lo = std::min(lo, 0.0);
    info.range = I.range_for(lo, hi);
    auto lut = make_field_lut(info.range.first, info.range.second);
    colour_by(spheres, values, lut);
    const bool with_section = o.section && !two_d;
    const Viewport v_main{0.0, 0.0, with_section ? kPanelLeft / 2 : kPanelLeft, kTitleBottom};
    vtkRenderer* ren = add_renderer(win, v_main);
    const ViewMapping m = fit_view(ren, v_main, W, H, view_bounds, main_cam);
    info.spheres_drawn += add_spheres(ren, spheres, m, {1.0, o.cull});
    if (o.walls && !two_d) add_walls(ren, I.summary.walls, box);
    if (with_section) {
      add_caption(ren, "whole specimen", H);
      const Viewport v_cut{kPanelLeft / 2, 0.0, kPanelLeft, kTitleBottom};
      vtkRenderer* cut_ren = add_renderer(win, v_cut);
      // The section looks at the x–z plane through the centre unless the main view already does.
      const CameraPreset cut_cam =
          main_cam == CameraPreset::Front ? CameraPreset::Side : CameraPreset::Front;
      const ViewMapping mc = fit_view(cut_ren, v_cut, W, H, box, cut_cam);
      info.spheres_drawn +=
          add_spheres(cut_ren, cut_behind(spheres, mc.focal, mc.basis.dir), mc, {1.0, o.cull});
      add_caption(cut_ren,
                  cut_cam == CameraPreset::Front ? "central section (x–z plane)"
                                                 : "central section (y–z plane)",
                  H);
    }
    const double mag = std::max(std::abs(info.range.first), std::abs(info.range.second));
    if (disp) {
      add_colour_bar(panel, lut, component_label(o.component), display_unit("m", mag), H);
      what = std::string("displacement ") + component_label(o.component);
    } else {
      add_colour_bar(panel, lut, o.array, display_unit(o.array_unit, mag), H);
      what = o.array;
    }
    break;
  }
  case Field::Cracks: {
    const Viewport v_main{0.0, 0.0, kPanelLeft, kTitleBottom};
    vtkRenderer* ren = add_renderer(win, v_main);
    const ViewMapping m = fit_view(ren, v_main, W, H, view_bounds, main_cam);
    colour_all(spheres, palette::specimen);
    CrackCounts k;
    if (two_d) {
      info.spheres_drawn += add_spheres(ren, spheres, m, {1.0, o.cull});
      const int before = actor_count(ren);
      k = add_cracks(ren, I.cracks, info.time, true, o.crack_scale);
      lift_new_actors(ren, before, m.basis, 2.5 * max_r);
    } else {
      k = add_cracks(ren, I.cracks, info.time, false, o.crack_scale);
      if (o.ghost) info.spheres_drawn += add_spheres(ren, spheres, m, {0.12, o.cull});
      if (o.walls) add_walls(ren, I.summary.walls, box);
    }
    add_legend(panel,
               {{palette::tensile_matrix, "tensile, matrix: " + std::to_string(k.tensile_matrix)},
                {palette::shear_matrix, "shear, matrix: " + std::to_string(k.shear_matrix)},
                {palette::tensile_joint, "tensile, joint: " + std::to_string(k.tensile_joint)},
                {palette::shear_joint, "shear, joint: " + std::to_string(k.shear_joint)},
                {palette::text, "total: " + std::to_string(k.total())}},
               H);
    what = "cracks";
    break;
  }
  case Field::Pressure: {
    auto fluid = read_fluid(files.fluid);
    const auto [lo, hi] = pressure_range(fluid);
    info.range = I.range_for(lo, hi);
    auto lut = make_field_lut(info.range.first, info.range.second);
    const Viewport v_main{0.0, 0.0, kPanelLeft, kTitleBottom};
    vtkRenderer* ren = add_renderer(win, v_main);
    const ViewMapping m = fit_view(ren, v_main, W, H, view_bounds, main_cam);
    colour_all(spheres, palette::specimen);
    info.spheres_drawn += add_spheres(ren, spheres, m, {1.0, o.cull});
    int before = actor_count(ren);
    add_fluid(ren, fluid, lut, I.summary.borehole);
    lift_new_actors(ren, before, m.basis, 2.2 * max_r);
    before = actor_count(ren);
    add_cracks(ren, I.cracks, info.time, two_d, o.crack_scale);
    lift_new_actors(ren, before, m.basis, 2.6 * max_r);
    const double mag = std::max(std::abs(info.range.first), std::abs(info.range.second));
    add_colour_bar(panel, lut, "p", display_unit("Pa", mag), H);
    what = "fluid pressure";
    break;
  }
  case Field::Forces: {
    auto contacts = read_contacts(files.contacts);
    const double fmax = max_abs_normal_force(contacts);
    info.range = o.range ? *o.range : I.range_for(0.0, fmax);
    const Viewport v_main{0.0, 0.0, kPanelLeft, kTitleBottom};
    vtkRenderer* ren = add_renderer(win, v_main);
    const ViewMapping m = fit_view(ren, v_main, W, H, view_bounds, main_cam);
    colour_all(spheres, palette::specimen);
    ForceChainStats st;
    if (two_d) {
      info.spheres_drawn += add_spheres(ren, spheres, m, {1.0, o.cull});
      const int before = actor_count(ren);
      st = add_force_chains(ren, contacts, info.range.second);
      lift_new_actors(ren, before, m.basis, 2.5 * max_r);
    } else {
      st = add_force_chains(ren, contacts, info.range.second);
      if (o.ghost) info.spheres_drawn += add_spheres(ren, spheres, m, {0.10, o.cull});
      if (o.walls) add_walls(ren, I.summary.walls, box);
    }
    const DisplayUnit u = display_unit("N", info.range.second);
    char buf[64];
    std::snprintf(buf, sizeof buf, "widest %.3g %s", info.range.second * u.factor, u.unit.c_str());
    add_legend(panel,
               {{palette::compression, "compression: " + std::to_string(st.compression)},
                {palette::tension, "tension: " + std::to_string(st.tension)},
                {palette::text, "|F_n| " + std::string(buf)}},
               H);
    what = "contact forces";
    break;
  }
  }
  add_title(title_ren, I.title_for(info.time) + "      [" + what + "]", H);
  const auto t_scene = std::chrono::steady_clock::now();
  auto image = I.ctx->render_and_capture();
  const auto t_draw = std::chrono::steady_clock::now();
  write_png(image, png);
  const auto t_end = std::chrono::steady_clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  info.seconds = secs(t_start, t_end);
  // Phase times for tuning (docs/RENDER.md): ROCKLAB_RENDER_PROFILE=1.
  if (const char* p = std::getenv("ROCKLAB_RENDER_PROFILE"); p && *p == '1')
    std::fprintf(stderr,
                 "[render] %s: read %.3f s, scene %.3f s, draw+readback %.3f s, png %.3f s\n",
                 png.c_str(), secs(t_start, t_read), secs(t_read, t_scene), secs(t_scene, t_draw),
                 secs(t_draw, t_end));
  return info;
}

} // namespace rl::render
