#include "render/anisotropy_figures.hpp"

#include "render/frame_renderer.hpp"
#include "render/io/run_dir.hpp"
#include "render/plot/history_plots.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace fs = std::filesystem;

namespace rl::render {

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open (expected an anisotropy sweep's summary)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  return j;
}

std::vector<double> numbers(const nlohmann::json& a, double scale = 1.0) {
  std::vector<double> v;
  if (!a.is_array()) return v;
  for (const auto& x : a)
    v.push_back(x.get<double>() * scale);
  return v;
}

std::string mpa_label(double pa) {
  char b[48];
  std::snprintf(b, sizeof b, "%g MPa", pa / 1e6);
  return b;
}

// One curve per series of `key` ("conventional" or "true_triaxial") of y against theta.
PlotSpec over_theta(const nlohmann::json& series, const std::string& title, const char* field,
                    double scale, const std::string& y_label, const char* label_by) {
  PlotSpec p{title, "bedding angle θ [°]", y_label, {}};
  for (const auto& s : series) {
    const auto th = numbers(s["theta"]);
    if (th.empty()) continue;
    p.series.push_back({std::string(label_by) + " = " + mpa_label(s.value(label_by, 0.0)), th,
                        numbers(s[field], scale), PlotStyle::LineAndPoints});
  }
  return p;
}

// K1 and K2 against the stress that varies along `series`.
PlotSpec k_over(const nlohmann::json& series, const std::string& title, const char* by) {
  PlotSpec p{title, std::string(by) + " [MPa]", "anisotropy degree", {}};
  PlotSeries k1{"K1 = q(90°) / q(0°)  (Eq. II.9)", {}, {}, PlotStyle::LineAndPoints},
      k2{"K2 = q_max / q_min  (Eq. II.10)", {}, {}, PlotStyle::LineAndPoints};
  for (const auto& s : series) {
    if (s["theta"].empty()) continue;
    const auto& a = s["strength_anisotropy"];
    const double x = s.value(by, 0.0) / 1e6;
    if (a.value("K1", 0.0) > 0) k1.x.push_back(x), k1.y.push_back(a.value("K1", 0.0));
    if (a.value("K2", 0.0) > 0) k2.x.push_back(x), k2.y.push_back(a.value("K2", 0.0));
  }
  p.series = {k1, k2};
  return p;
}

// Young's modulus against theta for the lowest confinement, with the Saint-Venant estimate
// 1/E = cos^2/E0 + sin^2/E90 from its end points.
PlotSpec young(const nlohmann::json& s) {
  PlotSpec p{"Young's modulus against bedding angle, σ3 = " + mpa_label(s.value("sigma3", 0.0)),
             "bedding angle θ [°]",
             "E [GPa]",
             {}};
  const auto th = numbers(s["theta"]);
  const auto e = numbers(s["young_modulus"], 1e-9);
  p.series.push_back({"measured", th, e, PlotStyle::LineAndPoints});
  double e0 = 0, e90 = 0;
  for (std::size_t k = 0; k < th.size(); ++k) {
    if (th[k] == 0) e0 = e[k];
    if (th[k] == 90) e90 = e[k];
  }
  if (e0 > 0 && e90 > 0) {
    PlotSeries sv{"Saint-Venant from E(0°), E(90°)", {}, {}};
    for (int d = 0; d <= 90; d += 5) {
      const double t = d * M_PI / 180, c = std::cos(t), si = std::sin(t);
      sv.x.push_back(d);
      sv.y.push_back(1 / (c * c / e0 + si * si / e90));
    }
    p.series.push_back(sv);
  }
  return p;
}

// The four crack classes of the tests at (sigma3, sigma2) against theta.
PlotSpec crack_classes(const nlohmann::json& tests, double s3, double s2) {
  const std::string where =
      s2 == s3 ? "σ3 = " + mpa_label(s3) : "σ3 = " + mpa_label(s3) + ", σ2 = " + mpa_label(s2);
  PlotSpec p{"Cracks by class, " + where, "bedding angle θ [°]", "cracks", {}};
  const char* keys[] = {"tensile_joint", "shear_joint", "tensile_matrix", "shear_matrix"};
  const char* names[] = {"tensile, joint", "shear, joint", "tensile, matrix", "shear, matrix"};
  std::vector<PlotSeries> s(4);
  for (int k = 0; k < 4; ++k)
    s[std::size_t(k)].name = names[k], s[std::size_t(k)].style = PlotStyle::LineAndPoints;
  std::vector<std::pair<double, const nlohmann::json*>> rows;
  for (const auto& t : tests)
    if (t.value("status", "") == "done" && t.value("sigma3", 0.0) == s3 &&
        t.value("sigma2", 0.0) == s2)
      rows.emplace_back(t.value("theta", 0.0), &t);
  std::sort(rows.begin(), rows.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (const auto& [th, t] : rows)
    for (int k = 0; k < 4; ++k) {
      s[std::size_t(k)].x.push_back(th);
      s[std::size_t(k)].y.push_back((*t)["cracks"].value(keys[k], 0.0));
    }
  p.series = s;
  return p;
}

std::string last_snapshot(const std::string& test_dir) {
  const std::string pvd = test_dir + "/particles.pvd";
  if (!fs::exists(pvd)) return "";
  const auto snaps = read_pvd(pvd);
  return snaps.empty() ? "" : snaps.back().vtu;
}

void render_one(const FrameOptions& base, Field field, const std::string& vtu,
                const std::string& png, const std::string& title, const std::string& array = "",
                std::optional<std::pair<double, double>> range = std::nullopt) {
  FrameOptions o = base;
  o.field = field;
  o.array = array;
  o.title = title;
  o.range = range;
  o.camera = field == Field::Cracks ? CameraPreset::Iso : CameraPreset::Auto;
  FrameRenderer r(o);
  r.render_snapshot(vtu, png);
}

} // namespace

bool is_anisotropy_sweep(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return !j.is_discarded() && j.is_object() && j.value("lab", "") == "anisotropy";
}

std::vector<std::string> anisotropy_figures(const std::string& dir,
                                            const AnisotropyFigureOptions& opt) {
  const std::string sum_path = dir + "/summary.json";
  const nlohmann::json sum = read_json(sum_path);
  if (sum.value("lab", "") != "anisotropy")
    throw std::runtime_error(sum_path + ": \"lab\" is not \"anisotropy\" (expected the summary of "
                                        "`rocklab anisotropy ... --out DIR`)");
  for (const char* k : {"tests", "conventional", "true_triaxial"})
    if (!sum.contains(k) || !sum[k].is_array())
      throw std::runtime_error(sum_path + ": missing array '" + std::string(k) + "'");
  const std::string out = dir + "/figures";
  fs::create_directories(out);
  std::vector<std::string> written;
  const auto& conv = sum["conventional"];
  const auto& tri = sum["true_triaxial"];
  const auto& tests = sum["tests"];
  {
    std::vector<std::pair<PlotSpec, std::string>> plots;
    if (!conv.empty()) {
      plots.emplace_back(over_theta(conv, "Peak deviator against bedding angle (σ2 = σ3)", "peak_q",
                                    1e-6, "peak q = σ1 − σ3 [MPa]", "sigma3"),
                         "peak_q_theta.png");
      plots.emplace_back(over_theta(conv, "Residual deviator against bedding angle (σ2 = σ3)",
                                    "residual_q", 1e-6, "residual q [MPa]", "sigma3"),
                         "residual_q_theta.png");
      if (conv.size() > 1)
        plots.emplace_back(k_over(conv, "Strength anisotropy against confinement", "sigma3"),
                           "k_sigma3.png");
      plots.emplace_back(young(conv[0]), "young_theta.png");
      for (const auto& s : conv)
        if (!s["theta"].empty()) {
          char name[64];
          std::snprintf(name, sizeof name, "cracks_theta_s3_%g.png", s.value("sigma3", 0.0) / 1e6);
          plots.emplace_back(crack_classes(tests, s.value("sigma3", 0.0), s.value("sigma3", 0.0)),
                             name);
        }
    }
    if (tri.size() > 1) {
      plots.emplace_back(over_theta(tri,
                                    "Peak deviator against bedding angle, σ3 = " +
                                        mpa_label(tri[0].value("sigma3", 0.0)),
                                    "peak_q", 1e-6, "peak q = σ1 − σ3 [MPa]", "sigma2"),
                         "peak_q_theta_sigma2.png");
      plots.emplace_back(
          k_over(tri, "Strength anisotropy against the intermediate stress", "sigma2"),
          "k_sigma2.png");
    }
    RenderContext ctx(std::min(opt.width, 1200), std::min(opt.height, 800), opt.backend);
    for (const auto& [spec, name] : plots) {
      const std::string path = out + "/" + name;
      plot_png(ctx, spec, path);
      written.push_back(path);
    }
  }
  if (!opt.maps) return written;
  // Which tests get maps.
  std::set<double> s3;
  if (!opt.map_sigma3.empty()) {
    s3.insert(opt.map_sigma3.begin(), opt.map_sigma3.end());
  } else if (!conv.empty()) {
    double lo = 1e300, near40 = 0;
    for (const auto& s : conv) {
      const double v = s.value("sigma3", 0.0);
      lo = std::min(lo, v);
      if (near40 == 0 || std::abs(v - 40e6) < std::abs(near40 - 40e6)) near40 = v;
    }
    s3 = {lo, near40};
  }
  double s2_max = 0;
  for (const auto& s : tri)
    s2_max = std::max(s2_max, s.value("sigma2", 0.0));
  FrameOptions base;
  base.width = opt.width;
  base.height = opt.height;
  base.backend = opt.backend;
  for (const auto& t : tests) {
    if (t.value("status", "") != "done") continue;
    const double a = t.value("sigma3", 0.0), b = t.value("sigma2", 0.0);
    const bool conv_map = a == b && s3.count(a);
    const bool tri_map = b > a && b == s2_max && opt.map_sigma3.empty();
    if (!conv_map && !tri_map) continue;
    const std::string name = t.value("name", std::string("test"));
    const std::string tdir = dir + "/" + t.value("dir", std::string());
    const std::string vtu = last_snapshot(tdir);
    char title[128];
    std::snprintf(title, sizeof title, "θ = %g°, σ3 = %g MPa%s", t.value("theta", 0.0), a / 1e6,
                  b > a ? (", σ2 = " + mpa_label(b)).c_str() : "");
    if (!vtu.empty()) {
      render_one(base, Field::Cracks, vtu, out + "/cracks_" + name + ".png", title);
      written.push_back(out + "/cracks_" + name + ".png");
      render_one(base, Field::Displacement, vtu, out + "/displacement_" + name + ".png", title);
      written.push_back(out + "/displacement_" + name + ".png");
    }
    const std::string fcoe = tdir + "/fcoe.vtu";
    if (fs::exists(fcoe)) {
      render_one(base, Field::Array, fcoe, out + "/fcoe_" + name + ".png",
                 std::string(title) + ", post-peak", opt.f_coe_array, std::make_pair(0.0, 1.0));
      written.push_back(out + "/fcoe_" + name + ".png");
    }
  }
  return written;
}

} // namespace rl::render
