// A whole run: frames with one colour range over the series, video, plots, ParaView extras.
// What `rocklab render <run-dir>` does.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "render/export/vtp_export.hpp"
#include "render/frame_renderer.hpp"
#include "render/video/ffmpeg.hpp"

namespace rl::render {

struct SeriesOptions {
  FrameOptions frame;
  std::string out_dir; // "" = <run-dir>/render
  bool video = false;
  VideoOptions video_options;
  bool plots = true;        // history.csv plots
  bool export_vtk = true;   // cracks.pvd / walls.vtp for ParaView
  int every = 1;            // render every n-th snapshot
  int reference_index = -1; // displacement relative to this snapshot index (-1: none)
};

struct SeriesResult {
  std::vector<std::string> frames;
  std::string video;
  std::vector<std::string> plots;
  ExportResult exported;
  std::pair<double, double> range{0, 0};
  double mean_frame_seconds = 0.0;
};

// Over the given snapshots (no rendering): the colour range of the field — displacement min/max
// (magnitude from 0), pressure min/max over the domains, forces 0..max |F_n| — and the box holding
// every particle (radii included) for a camera that stays put.
struct SeriesStats {
  std::pair<double, double> range{0, 0};
  std::array<double, 6> bounds{0, 0, 0, 0, 0, 0};
};
SeriesStats series_stats(const std::vector<SnapshotEntry>& snapshots, const FrameOptions& frame);

SeriesResult render_series(const std::string& run_dir, const SeriesOptions& options);

} // namespace rl::render
