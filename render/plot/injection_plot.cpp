#include "render/plot/injection_plot.hpp"

#include "render/io/history.hpp"
#include "render/plot/history_plots.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rl::render {

void injection_pressure_plot(const std::string& run_dir, const std::string& png, int width,
                             int height, Backend backend) {
  namespace fs = std::filesystem;
  const std::string hist = (fs::path(run_dir) / "history.csv").string();
  const std::string sum = (fs::path(run_dir) / "summary.json").string();
  const auto h = read_history(hist);
  if (!h || h->time.empty()) throw std::runtime_error(hist + ": missing or empty");
  const int pc = h->column_containing("injection_pressure");
  if (pc < 0) throw std::runtime_error(hist + ": no column 'injection_pressure'");
  std::ifstream in(sum);
  if (!in) throw std::runtime_error(sum + ": cannot open");
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(sum + ": not valid JSON (" + e.what() + ")");
  }
  if (!s.contains("injection") || !s["injection"].contains("stages"))
    throw std::runtime_error(sum + ": no \"injection\" \"stages\" (not an injection run)");
  const auto& inj = s["injection"];
  const auto& st = inj["stages"];
  // Times of the stages are counted from the injection start: the first history row after it.
  const double t_start = inj.value("start_time", 0.0);
  const double tmax = *std::max_element(h->time.begin(), h->time.end()) - t_start;
  const bool ms = tmax < 1.0;
  const double tf = ms ? 1e3 : 1.0;
  std::vector<double> t, p = h->table.numbers(pc);
  for (double v : h->time)
    t.push_back((v - t_start) * tf);
  for (auto& v : p)
    v *= 1e-6;
  PlotSpec spec{"Bore pressure",
                ms ? "time since injection start [ms]"
                   : "time since injection "
                     "start [s]",
                "pressure [MPa]",
                {}};
  spec.series.push_back({"bore pressure", t, p, PlotStyle::Line});
  auto mark = [&](const char* label, double time, double pressure) {
    if (time < 0) return;
    char b[160];
    std::snprintf(b, sizeof b, "%s: %.3g %s, %.4g MPa", label, time * tf, ms ? "ms" : "s",
                  pressure * 1e-6);
    spec.series.push_back({b, {time * tf}, {pressure * 1e-6}, PlotStyle::Points});
  };
  if (st.contains("alpha1") && st["alpha1"].value("seen", false))
    mark("alpha1 first crack at the bore", st["alpha1"].value("time", -1.0),
         st["alpha1"].value("pressure", 0.0));
  mark("alpha2 breakdown p_b", st["breakdown"].value("time", -1.0),
       st["breakdown"].value("pressure", 0.0));
  if (st["drop"].value("seen", false))
    mark("drop (through fracture)", st["drop"].value("time", -1.0),
         st["drop"].value("pressure", 0.0));
  mark("end", st["end"].value("time", -1.0), st["end"].value("pressure", 0.0));
  if (inj.contains("kirsch")) {
    const double pk = inj["kirsch"].value("breakdown_pressure", 0.0) * 1e-6;
    char b[96];
    std::snprintf(b, sizeof b, "Eq. III.13: %.4g MPa", pk);
    spec.series.push_back({b, {t.front(), t.back()}, {pk, pk}, PlotStyle::Line});
  }
  fs::create_directories(fs::path(png).parent_path());
  RenderContext ctx(width, height, backend);
  plot_png(ctx, spec, png);
}

} // namespace rl::render
