// Render one snapshot of a run to a PNG. The API `rocklab run` uses to draw frames during a run,
// and the per-frame worker of `rocklab render`.
//
// Cost model: constructing a FrameRenderer only stores the options. The GL context, VTK objects
// and run-directory files are touched on the first render_snapshot() call, so a run that asks for
// no pictures (and keeps no FrameRenderer, or never calls it) does no VTK work at all.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "render/backend/render_context.hpp"
#include "render/scene/camera.hpp"
#include "render/scene/particles.hpp"

namespace rl::render {

// Array: particles coloured by any scalar point array of the snapshot (FrameOptions::array), e.g.
// the anisotropy lab's localisation coefficient f_coe (docs/ANISOTROPY.md), drawn like the
// displacement (whole specimen and central section).
enum class Field { Displacement, Cracks, Pressure, Forces, Array };
Field parse_field(const std::string& name); // displacement|cracks|pressure|forces|array; throws
const char* field_name(Field f);

struct FrameOptions {
  Field field = Field::Displacement;
  Component component = Component::Magnitude; // displacement: |u| or one component
  std::string array;                          // Field::Array: the point array's name
  std::string array_unit = "1";               // ... and its SI unit on the colour bar
  int width = 1280, height = 720;
  Backend backend = Backend::Auto;
  CameraPreset camera = CameraPreset::Auto;
  // Fixed colour range in SI units (m for displacement, Pa for pressure; for forces the |F_n| in N
  // that gets the widest tube). Unset: the range grows over the frames rendered so far (a series
  // render computes it over the whole series first and sets it).
  std::optional<std::pair<double, double>> range;
  // Fixed camera box (xmin,xmax,ymin,ymax,zmin,zmax in m). Unset: the union of the particle
  // bounds of the frames rendered so far (a series render sets it over the whole series).
  std::optional<std::array<double, 6>> bounds;
  bool section = true; // displacement (3D): central section cut-away beside the whole specimen
  bool ghost = true;   // cracks/forces (3D): faded outer shell of the intact specimen
  bool walls = true;
  bool cull =
      true; // CPU occlusion culling of hidden spheres (off only to check it changes nothing)
  double crack_scale = 1.0;  // crack disc radius = bond radius × crack_scale
  std::string reference_vtu; // displacement relative to this snapshot (matched by particle id)
  std::string run_dir;       // summary.json, cracks.csv, history.csv; "" = the snapshot's run
  std::string title;         // title prefix; "" = the run directory's name
};

struct FrameInfo {
  double time = 0.0;                         // s, the snapshot's TIME
  std::size_t particles = 0;                 // in the snapshot
  std::size_t spheres_drawn = 0;             // after cut and occlusion culling, over all views
  std::pair<double, double> range{0.0, 0.0}; // colour range used (SI)
  double seconds = 0.0;                      // wall time of this call (read, build, render, PNG)
};

class FrameRenderer {
public:
  explicit FrameRenderer(FrameOptions options);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // Reads snapshots/particles_NNNNNN.vtu (and its contacts/fluid companions as the field needs),
  // renders and writes `png_path` (directories created). Throws std::runtime_error naming the file
  // and field on bad input.
  FrameInfo render_snapshot(const std::string& vtu_path, const std::string& png_path);

  // Fixes the colour range from now on (SI units, see FrameOptions::range).
  void set_range(double lo, double hi);
  const FrameOptions& options() const;
  // The GL backend in use; Auto until the first frame creates the context.
  Backend backend() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace rl::render
