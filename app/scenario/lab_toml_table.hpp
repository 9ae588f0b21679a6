// Reading one TOML table with every key checked, for the lab scenario parsers (triaxial,
// rockfall): unknown keys, wrong types and bad values fail with file:line and what was expected,
// by the same rules as scenario.cpp's reader.
#pragma once

#include "scenario/scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace rl::lab_toml {

// One TOML table, every key checked (the same rules and messages as scenario.cpp's reader).
class Table {
public:
  Table(const toml::table& t, std::string where, const std::string& file)
      : t_(t), where_(std::move(where)), file_(file) {}

  void finish() const {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (asked_.count(key)) continue;
      std::string known;
      for (const auto& u : asked_)
        known += (known.empty() ? "" : ", ") + u;
      fail(v, "unknown key '" + key + "' in " + where_ + " (expected one of: " + known + ")");
    }
  }
  bool has(const std::string& k) {
    asked_.insert(k);
    return t_.contains(k);
  }
  double number(const std::string& k, double def) {
    const toml::node* n = get(k);
    if (!n) return def;
    if (!n->is_number()) fail(*n, "'" + k + "' in " + where_ + " must be a number");
    return n->value<double>().value();
  }
  double positive(const std::string& k, double def) {
    const double v = number(k, def);
    if (t_.contains(k) && !(v > 0)) fail(*t_.get(k), "'" + k + "' in " + where_ + " must be > 0");
    return v;
  }
  double non_negative(const std::string& k, double def) {
    const double v = number(k, def);
    if (t_.contains(k) && !(v >= 0)) fail(*t_.get(k), "'" + k + "' in " + where_ + " must be >= 0");
    return v;
  }
  double fraction(const std::string& k, double def) {
    const double v = number(k, def);
    if (t_.contains(k) && !(v > 0 && v < 1))
      fail(*t_.get(k), "'" + k + "' in " + where_ + " must be in (0, 1)");
    return v;
  }
  bool boolean(const std::string& k, bool def) {
    const toml::node* n = get(k);
    if (!n) return def;
    if (!n->is_boolean()) fail(*n, "'" + k + "' in " + where_ + " must be true or false");
    return n->value<bool>().value();
  }
  long integer(const std::string& k, long def, long min) {
    const toml::node* n = get(k);
    if (!n) return def;
    if (!n->is_integer()) fail(*n, "'" + k + "' in " + where_ + " must be an integer");
    const long v = long(n->value<int64_t>().value());
    if (v < min) fail(*n, "'" + k + "' in " + where_ + " must be >= " + std::to_string(min));
    return v;
  }
  std::string choice(const std::string& k, const std::string& def,
                     const std::vector<std::string>& allowed) {
    const toml::node* n = get(k);
    if (!n) return def;
    if (!n->is_string()) fail(*n, "'" + k + "' in " + where_ + " must be a string");
    const std::string v = n->value<std::string>().value();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string a;
      for (const auto& s : allowed)
        a += (a.empty() ? "" : ", ") + s;
      fail(*n, "'" + k + "' in " + where_ + " must be one of: " + a + " (got '" + v + "')");
    }
    return v;
  }
  std::vector<double> numbers(const std::string& k) {
    const toml::node* n = get(k);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a || a->empty() ||
        !std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_number(); }))
      fail(*n, "'" + k + "' in " + where_ + " must be a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a)
      out.push_back(e.value<double>().value());
    return out;
  }
  const toml::node* node(const std::string& k) { return t_.get(k); }
  const std::string& where() const { return where_; } // "[bond]", ...
  [[noreturn]] void fail(const toml::node& n, const std::string& msg) const {
    throw ScenarioError(file_ + ":" + std::to_string(n.source().begin.line) + ": " + msg);
  }
  [[noreturn]] void fail_here(const std::string& msg) const { fail(t_, msg); }

private:
  const toml::node* get(const std::string& k) {
    asked_.insert(k);
    return t_.get(k);
  }
  const toml::table& t_;
  std::string where_;
  const std::string& file_;
  std::set<std::string> asked_;
};

inline const toml::table& sub(const toml::table& root, const std::string& k,
                              const std::string& file, bool required) {
  static const toml::table empty;
  const toml::node* n = root.get(k);
  if (!n) {
    if (required) throw ScenarioError(file + ":1: the file needs a [" + k + "] table");
    return empty;
  }
  if (!n->is_table())
    throw ScenarioError(file + ":" + std::to_string(n->source().begin.line) + ": '" + k +
                        "' must be a table, written [" + k + "]");
  return *n->as_table();
}

// The file's text parsed; a syntax error as file:line: what the parser says.
inline toml::table parse(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(file + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
}

} // namespace rl::lab_toml
