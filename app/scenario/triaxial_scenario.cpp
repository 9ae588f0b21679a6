#include "scenario/triaxial_scenario.hpp"

#include "bond/bond_registry.hpp"
#include "lab/calibration.hpp"

#include "scenario/lab_toml_table.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace rl {

namespace {

using lab_toml::sub;
using lab_toml::Table;

void read_specimen(Table& t, TriaxialScenario& s) {
  SpecimenSpec& p = s.specimen;
  s.specimen_file = t.choice("file", "", {});
  s.save_file = t.choice("save", "", {});
  p.shape = t.choice("shape", "cylinder", {"cylinder", "cuboid"}) == "cylinder"
                ? SpecimenShape::Cylinder
                : SpecimenShape::Cuboid;
  p.count = std::size_t(t.integer("count", long(p.count), 2));
  p.aspect = t.positive("aspect", p.aspect);
  p.depth_ratio = t.positive("depth_ratio", p.depth_ratio);
  p.seed = std::uint64_t(t.integer("seed", long(p.seed), 0));
  p.density = t.positive("density", p.density);
  p.locked_stress = t.positive("locked_stress", p.locked_stress);
  s.rebond = t.has("gap_ratio") || t.has("coordination");
  p.gap_ratio = t.positive("gap_ratio", p.gap_ratio);
  p.coordination = t.non_negative("coordination", 0.0);
  if (t.has("gap_ratio") && p.coordination > 0)
    t.fail(*t.node("coordination"),
           "[specimen]: give either 'gap_ratio' or 'coordination' (bonds per sphere), not both");
  p.overlap_ratio = t.positive("overlap_ratio", p.overlap_ratio);
  p.max_steps = std::uint64_t(t.integer("max_steps", long(p.max_steps), 1));
  const double scale = t.positive("grade_scale", 1.0);
  const std::vector<double> radius = t.numbers("radius"), frac = t.numbers("fraction");
  if (t.has("radius") != t.has("fraction"))
    t.fail_here("[specimen]: give both 'radius' and 'fraction' grades");
  if (!radius.empty()) {
    if (radius.size() != frac.size())
      t.fail(*t.node("fraction"), "'fraction' in [specimen] needs one value per 'radius' grade");
    for (double r : radius)
      if (!(r > 0)) t.fail(*t.node("radius"), "'radius' grades in [specimen] must be > 0");
    for (double f : frac)
      if (!(f >= 0)) t.fail(*t.node("fraction"), "'fraction' in [specimen] must be >= 0");
    p.grades = {radius, frac};
    for (auto& r : p.grades.radius)
      r *= scale;
  } else {
    p.grades = thesis_fig2_grades(scale);
  }
  t.finish();
}

void read_bond(Table& t, TriaxialSpec& ts, const SpecimenSpec& sp) {
  std::vector<std::string> models;
  for (std::size_t k = 0; k < kBondModelCount; ++k)
    models.push_back(bond_model_name(k));
  ts.model = t.choice("model", "new_bond", models);
  BondParams& b = ts.bond;
  b.name = "matrix";
  // The grades' mean radius R, for Eqs. 6-7.
  double rs = 0, fs = 0;
  for (std::size_t k = 0; k < sp.grades.radius.size(); ++k)
    rs += sp.grades.radius[k] * sp.grades.fraction[k], fs += sp.grades.fraction[k];
  const double R = rs / fs;
  // Stiffness: given directly, or from Eq. 6 with E_c (and k_r) and the grades' mean radius.
  if (t.has("E_c")) {
    if (t.has("kn")) t.fail(*t.node("kn"), "[bond]: give either 'kn' or 'E_c' (Eq. 6), not both");
    b.kn = calib::normal_stiffness(t.positive("E_c", 0), R);
    b.ks = calib::shear_stiffness(b.kn, t.positive("k_r", 1.0));
  } else {
    b.kn = t.positive("kn", 1.516e9);
    b.ks = t.non_negative("ks", b.kn);
  }
  b.beta_n = t.non_negative("damping_normal", 0);
  b.beta_s = t.non_negative("damping_shear", 0);
  // Strengths: given as forces, or from Eq. 7 with the cement's stresses sigma_c, tau_c (Pa):
  // phi_nt = 4 sigma_c R^2, phi_s = 4 tau_c R^2 (so a rescaled specimen keeps its strength).
  for (const auto& [force, stress] : {std::pair{"phi_nt", "sigma_c"}, std::pair{"phi_s", "tau_c"}})
    if (t.has(force) && t.has(stress))
      t.fail(*t.node(stress), std::string("[bond]: give either '") + force + "' or '" + stress +
                                  "' (Eq. 7), not both");
  b.phi_nt = t.has("sigma_c") ? calib::tensile_strength(t.positive("sigma_c", 0), R)
                              : t.non_negative("phi_nt", 0.32e5);
  b.phi_s = t.has("tau_c") ? calib::shear_strength(t.positive("tau_c", 0), R)
                           : t.non_negative("phi_s", 0.9e5);
  // Table 1 prints tan_phi1 = 0.27, tan_phi2 = 1.7; the text (Eq. 4 and ch. II) requires
  // phi2 < phi1, so the defaults read the pair as the text says (docs/TRIAXIAL.md).
  b.tan_phi1 = t.non_negative("tan_phi1", 1.7);
  b.tan_phi2 = t.non_negative("tan_phi2", 0.27);
  b.phi_ncr = t.non_negative("phi_ncr", 2.1e5);
  b.tan_phi_r = t.non_negative("tan_phi_r", 0.3);
  b.residual_single_friction = t.choice("residual", "eq5", {"eq5", "single"}) == "single";
  b.radius_multiplier = t.positive("radius_multiplier", 1.0);
  b.kn_bar = t.non_negative("kn_bar", 0);
  b.ks_bar = t.non_negative("ks_bar", 0);
  b.sigma_bar = t.non_negative("sigma_bar", 0);
  b.tau_bar = t.non_negative("tau_bar", 0);
  if (ts.model == "parallel_bond" && !(b.kn_bar > 0 && b.sigma_bar > 0 && b.tau_bar > 0))
    t.fail_here("[bond]: parallel_bond needs kn_bar, sigma_bar and tau_bar > 0");
  t.finish();
}

void read_test(Table& t, TriaxialScenario& s) {
  TriaxialSpec& p = s.test;
  const std::string path = t.choice(
      "path", "compression",
      {"compression", "uniaxial", "lateral_extension", "axial_extension", "true_triaxial"});
  p.path = path == "compression"         ? TriaxialPath::Compression
           : path == "uniaxial"          ? TriaxialPath::Uniaxial
           : path == "lateral_extension" ? TriaxialPath::LateralExtension
           : path == "axial_extension"   ? TriaxialPath::AxialExtension
                                         : TriaxialPath::TrueTriaxial;
  p.sigma3 = t.non_negative("sigma3", p.path == TriaxialPath::Uniaxial ? 0 : 5e6);
  if (p.path != TriaxialPath::Uniaxial && !(p.sigma3 > 0))
    t.fail(*t.node("sigma3"),
           "'sigma3' in [test] must be > 0 for a confined test (or path = \"uniaxial\")");
  s.confinements = t.numbers("confinements");
  for (double c : s.confinements)
    if (!(c >= 0)) t.fail(*t.node("confinements"), "'confinements' in [test] must be >= 0 (Pa)");
  // True triaxial (cuboid, ch. I Sect. 5.3): sigma2 on the y walls, sigma3 on the x walls.
  const bool cube_path = p.path == TriaxialPath::TrueTriaxial;
  for (const char* k : {"sigma2", "sigma2_values", "ramp_steps"})
    if (t.has(k) && !cube_path)
      t.fail(*t.node(k), std::string("'") + k + "' in [test] needs path = \"true_triaxial\"");
  p.sigma2 = t.positive("sigma2", p.sigma3);
  if (p.sigma2 < p.sigma3)
    t.fail(*t.node("sigma2"), "'sigma2' in [test] must be >= sigma3 (the x walls carry the "
                              "minor principal stress)");
  s.sigma2_values = t.numbers("sigma2_values");
  for (double v : s.sigma2_values)
    if (!(v >= p.sigma3))
      t.fail(*t.node("sigma2_values"), "'sigma2_values' in [test] must be >= sigma3 (Pa)");
  p.ramp_steps = std::uint64_t(t.integer("ramp_steps", 0, 0));
  if (cube_path && s.specimen.shape != SpecimenShape::Cuboid && s.specimen_file.empty())
    t.fail(*t.node("path"), "path = \"true_triaxial\" in [test] needs shape = \"cuboid\" in "
                            "[specimen]");
  if (p.path == TriaxialPath::Uniaxial && s.specimen.shape == SpecimenShape::Cuboid)
    t.fail(*t.node("path"), "path = \"uniaxial\" in [test] drives cylinder specimens only (a "
                            "cuboid needs sigma3 > 0)");
  p.grain_friction = t.non_negative("grain_friction", p.grain_friction);
  p.wall_stiffness_ratio = t.positive("wall_stiffness_ratio", p.wall_stiffness_ratio);
  p.mass_scale = t.positive("mass_scale", p.mass_scale);
  p.local_damping = t.non_negative("local_damping", p.local_damping);
  if (p.local_damping >= 1)
    t.fail(*t.node("local_damping"), "'local_damping' in [test] must be < 1");
  p.safety_factor = t.fraction("safety_factor", p.safety_factor);
  p.strain_per_step = t.positive("strain_per_step", p.strain_per_step);
  p.strain_rate = t.non_negative("strain_rate", 0);
  p.stop_fraction = t.fraction("stop_fraction", p.stop_fraction);
  p.post_peak_strain = t.non_negative("post_peak_strain", p.post_peak_strain);
  p.max_strain = t.positive("max_strain", p.max_strain);
  p.consolidation_tolerance = t.fraction("consolidation_tolerance", p.consolidation_tolerance);
  p.max_consolidation_steps =
      std::uint64_t(t.integer("max_consolidation_steps", long(p.max_consolidation_steps), 1));
  p.record_every = std::uint64_t(t.integer("record_every", long(p.record_every), 1));
  p.snapshot_every = std::uint64_t(t.integer("snapshot_every", 0, 0));
  p.threads = int(t.integer("threads", 0, 0));
  s.specimen.threads = p.threads;
  t.finish();
}

} // namespace

TriaxialScenario parse_triaxial_scenario(const std::string& text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(file + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
  TriaxialScenario s;
  s.path = file;
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (key != "title" && key != "specimen" && key != "bond" && key != "test")
      throw ScenarioError(file + ":" + std::to_string(v.source().begin.line) + ": unknown key '" +
                          key + "' (expected one of: title, specimen, bond, test)");
  }
  if (const toml::node* t = root.get("title")) {
    if (!t->is_string())
      throw ScenarioError(file + ":" + std::to_string(t->source().begin.line) +
                          ": 'title' must be a string");
    s.title = t->value<std::string>().value();
  }
  Table spec(sub(root, "specimen", file, true), "[specimen]", file);
  read_specimen(spec, s);
  Table test(sub(root, "test", file, false), "[test]", file);
  read_test(test, s);
  Table bond(sub(root, "bond", file, true), "[bond]", file);
  read_bond(bond, s.test, s.specimen);
  // Paths of specimen files are relative to the scenario.
  const auto dir = std::filesystem::path(file).parent_path();
  auto resolve = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative()) p = (dir / p).string();
  };
  resolve(s.specimen_file);
  resolve(s.save_file);
  return s;
}

TriaxialScenario load_triaxial_scenario(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_triaxial_scenario(ss.str(), path);
}

Specimen scenario_specimen(const TriaxialScenario& s) {
  if (!s.specimen_file.empty() && std::filesystem::exists(s.specimen_file + ".json")) {
    Specimen sp = load_specimen(s.specimen_file);
    if (s.rebond)
      select_bond_pairs(sp, s.specimen.gap_ratio * sp.mean_radius(), s.specimen.coordination);
    return sp;
  }
  Specimen sp = make_specimen(s.specimen);
  const std::string save = !s.save_file.empty() ? s.save_file : s.specimen_file;
  if (!save.empty()) {
    std::filesystem::create_directories(std::filesystem::path(save).parent_path());
    save_specimen(sp, save);
  }
  return sp;
}

} // namespace rl
