// A probe watches a run and measures something (a restitution coefficient, the onset of rolling,
// the load on a floor...). Probes are called once per step (not per contact), add columns to
// history.csv, may end the run, and report their results (measured beside analytic values) into
// summary.json.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rl {

class Simulation;

class Probe {
public:
  virtual ~Probe() = default;
  virtual std::string name() const = 0;
  virtual void on_start(const Simulation&) {} // before the first step
  virtual void on_step(const Simulation&) {}  // after each step
  virtual bool wants_stop() const { return false; }
  virtual void columns(std::vector<std::string>&) const {}
  virtual void values(const Simulation&, std::vector<double>&) const {}
  virtual nlohmann::json results(const Simulation&) const = 0;
};

} // namespace rl
