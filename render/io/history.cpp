#include "render/io/history.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace rl::render {
namespace {

std::string lower(std::string s) {
  for (auto& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

} // namespace

bool is_energy_column(const std::string& name) {
  // engine/record/history.cpp: the ledger columns, in J.
  static const char* ledger[] = {"kinetic_translation", "kinetic_rotation",   "strain",
                                 "potential",           "dissipated_viscous", "dissipated_friction",
                                 "dissipated_local",    "dissipated_bond",    "wall_work",
                                 "ledger_total"};
  for (const char* l : ledger)
    if (name == l) return true;
  const std::string low = lower(name);
  const std::string suffix = "_energy";
  return low.size() > suffix.size() &&
         low.compare(low.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<int> History::columns_containing(const std::string& needle) const {
  std::vector<int> out;
  const std::string n = lower(needle);
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    const std::string h = lower(table.header[i]);
    if (h == "step" || h == "time") continue;
    if (is_energy_column(table.header[i])) continue;
    if (h.find(n) != std::string::npos) out.push_back(static_cast<int>(i));
  }
  return out;
}

int History::column_containing(const std::string& needle) const {
  const auto c = columns_containing(needle);
  return c.empty() ? -1 : c.front();
}

double History::at(int column, double t) const {
  const std::size_t n = time.size();
  if (n == 0 || column < 0) return std::nan("");
  if (t <= time.front()) return table.number(0, column);
  if (t >= time.back()) return table.number(n - 1, column);
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  const std::size_t j = static_cast<std::size_t>(it - time.begin());
  const double t0 = time[j - 1], t1 = time[j];
  const double a = table.number(j - 1, column), b = table.number(j, column);
  return t1 > t0 ? a + (b - a) * (t - t0) / (t1 - t0) : b;
}

std::optional<History> read_history(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  History h;
  h.table = read_csv(path);
  h.time = h.table.numbers(h.table.require("time"));
  return h;
}

std::string state_annotation(const History& h, double t) {
  std::string out;
  char buf[96];
  if (const int c = h.column_containing("strain"); c >= 0) {
    std::snprintf(buf, sizeof buf, "ε = %.3g %%", 100.0 * h.at(c, t));
    out += buf;
  }
  int stress = h.column_containing("axial_stress");
  if (stress < 0) stress = h.column_containing("stress");
  if (const int c = stress; c >= 0) {
    std::snprintf(buf, sizeof buf, "%sσ = %.3g MPa", out.empty() ? "" : ",  ", 1e-6 * h.at(c, t));
    out += buf;
  }
  return out;
}

} // namespace rl::render
