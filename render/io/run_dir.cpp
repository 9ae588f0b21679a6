#include "render/io/run_dir.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace rl::render {
namespace {

std::string attribute(const std::string& tag, const std::string& name) {
  const std::regex re("\\b" + name + "\\s*=\\s*\"([^\"]*)\"");
  std::smatch m;
  if (std::regex_search(tag, m, re)) return m[1].str();
  return {};
}

std::string replace_stem(const std::string& vtu_path, const std::string& kind) {
  fs::path p(vtu_path);
  std::string name = p.filename().string();
  const std::string prefix = "particles_";
  if (name.rfind(prefix, 0) != 0) return {};
  name = kind + "_" + name.substr(prefix.size());
  return (p.parent_path() / fs::path(name).replace_extension(".vtp")).string();
}

Vec3 vec3(const nlohmann::json& j, const std::string& where, const char* key, const Vec3& dflt,
          bool required) {
  if (!j.contains(key)) {
    if (required) throw std::runtime_error(where + ": missing field '" + key + "'");
    return dflt;
  }
  const auto& a = j.at(key);
  if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
    throw std::runtime_error(where + ": field '" + key + "' must be an array of 3 numbers");
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

double number(const nlohmann::json& j, const std::string& where, const char* key, bool required) {
  if (!j.contains(key)) {
    if (required) throw std::runtime_error(where + ": missing field '" + key + "'");
    return 0.0;
  }
  if (!j.at(key).is_number())
    throw std::runtime_error(where + ": field '" + key + "' must be a number");
  return j.at(key).get<double>();
}

} // namespace

SnapshotEntry companions_of(const std::string& vtu_path, double time) {
  SnapshotEntry e;
  e.time = time;
  e.vtu = vtu_path;
  e.contacts = replace_stem(vtu_path, "contacts");
  e.fluid = replace_stem(vtu_path, "fluid");
  return e;
}

std::vector<SnapshotEntry> read_pvd(const std::string& pvd_path) {
  std::ifstream in(pvd_path);
  if (!in) throw std::runtime_error(pvd_path + ": cannot open (no snapshots written?)");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find("<Collection") == std::string::npos)
    throw std::runtime_error(pvd_path + ": not a ParaView collection (no <Collection>)");
  const fs::path base = fs::path(pvd_path).parent_path();
  std::vector<SnapshotEntry> out;
  const std::regex tag_re("<DataSet\\b[^>]*>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), tag_re);
       it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    const std::string file = attribute(tag, "file");
    const std::string ts = attribute(tag, "timestep");
    if (file.empty()) throw std::runtime_error(pvd_path + ": <DataSet> without 'file': " + tag);
    double t = 0.0;
    try {
      t = ts.empty() ? 0.0 : std::stod(ts);
    } catch (const std::exception&) {
      throw std::runtime_error(pvd_path + ": <DataSet> 'timestep' is not a number: " + tag);
    }
    fs::path f(file);
    if (f.is_relative()) f = base / f;
    out.push_back(companions_of(f.lexically_normal().string(), t));
  }
  if (out.empty()) throw std::runtime_error(pvd_path + ": no <DataSet> entries");
  std::stable_sort(out.begin(), out.end(),
                   [](const SnapshotEntry& a, const SnapshotEntry& b) { return a.time < b.time; });
  return out;
}

RunSummary read_summary(const std::string& path) {
  RunSummary s;
  std::ifstream in(path);
  if (!in) return s;
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  // The scenario echo names the lab; camera presets key on it.
  if (j.contains("scenario") && j["scenario"].is_object()) {
    const auto& sc = j["scenario"];
    for (const char* key : {"type", "lab", "test"})
      if (sc.contains(key) && sc[key].is_string()) {
        s.scenario_type = sc[key].get<std::string>();
        break;
      }
  }
  if (j.contains("walls")) {
    if (!j["walls"].is_array()) throw std::runtime_error(path + ": field 'walls' must be an array");
    int i = 0;
    for (const auto& w : j["walls"]) {
      const std::string where = path + ": walls[" + std::to_string(i++) + "]";
      if (!w.is_object() || !w.contains("type") || !w["type"].is_string())
        throw std::runtime_error(where + ": missing string field 'type'");
      Wall wall;
      const std::string type = w["type"].get<std::string>();
      if (w.contains("name") && w["name"].is_string()) wall.name = w["name"].get<std::string>();
      wall.point = vec3(w, where, "point", {}, true);
      if (type == "plane") {
        wall.type = Wall::Type::Plane;
        wall.normal = vec3(w, where, "normal", {}, true);
      } else if (type == "rectangle") {
        wall.type = Wall::Type::Rectangle;
        wall.u = vec3(w, where, "u", {}, true);
        wall.v = vec3(w, where, "v", {}, true);
        if (!w.contains("half_extent") || !w["half_extent"].is_array() ||
            w["half_extent"].size() != 2)
          throw std::runtime_error(where + ": field 'half_extent' must be an array of 2 numbers");
        wall.half_extent = {w["half_extent"][0].get<double>(), w["half_extent"][1].get<double>()};
        wall.normal = vec3(w, where, "normal", {0, 0, 1}, false);
      } else if (type == "cylinder") {
        wall.type = Wall::Type::Cylinder;
        wall.axis = vec3(w, where, "axis", {}, true);
        wall.radius = number(w, where, "radius", true);
        wall.half_length = number(w, where, "half_length", true);
      } else if (type == "disk") {
        wall.type = Wall::Type::Disk;
        wall.normal = vec3(w, where, "normal", {}, true);
        wall.radius = number(w, where, "radius", true);
      } else {
        throw std::runtime_error(where + ": field 'type' is '" + type +
                                 "', expected plane, rectangle, cylinder or disk");
      }
      s.walls.push_back(wall);
    }
  }
  if (j.contains("borehole")) {
    const auto& b = j["borehole"];
    const std::string where = path + ": borehole";
    if (!b.is_object()) throw std::runtime_error(where + ": must be an object");
    s.borehole = Borehole{vec3(b, where, "center", {}, true), number(b, where, "radius", true)};
  }
  return s;
}

std::vector<Crack> read_cracks(const std::string& path) {
  std::vector<Crack> out;
  if (!fs::exists(path)) return out;
  const CsvTable t = read_csv(path);
  const int ct = t.require("time"), cx = t.require("x"), cy = t.require("y"), cz = t.require("z"),
            cnx = t.require("nx"), cny = t.require("ny"), cnz = t.require("nz"),
            cr = t.require("radius"), cm = t.require("mode"), cf = t.require("family");
  out.reserve(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Crack c;
    c.time = t.number(r, ct);
    c.x = {t.number(r, cx), t.number(r, cy), t.number(r, cz)};
    c.n = {t.number(r, cnx), t.number(r, cny), t.number(r, cnz)};
    c.radius = t.number(r, cr);
    const std::string& mode = t.rows[r][static_cast<std::size_t>(cm)];
    const std::string& family = t.rows[r][static_cast<std::size_t>(cf)];
    const std::string where = path + ":" + std::to_string(t.line_of_row[r]);
    if (mode == "tensile")
      c.shear = false;
    else if (mode == "shear")
      c.shear = true;
    else
      throw std::runtime_error(where + ": column 'mode' is '" + mode +
                               "', expected tensile or shear");
    if (family == "matrix")
      c.joint = false;
    else if (family == "joint")
      c.joint = true;
    else
      throw std::runtime_error(where + ": column 'family' is '" + family +
                               "', expected matrix or joint");
    out.push_back(c);
  }
  return out;
}

} // namespace rl::render
