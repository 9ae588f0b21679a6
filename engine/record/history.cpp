#include "record/history.hpp"

#include "core/error.hpp"
#include "core/simulation.hpp"
#include "fluid/fluid_network.hpp"
#include "lab/probe.hpp"

#include <cerrno>
#include <cstring>

namespace rl {

HistoryWriter::HistoryWriter(const std::string& path, const Simulation& sim,
                             const std::vector<Probe*>& probes)
    : probes_(probes) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  // Without the energy ledger (SceneOptions::energy false) the ledger columns are left out.
  columns_ = {"step", "time"};
  if (sim.ledger_on())
    columns_.insert(columns_.end(),
                    {"kinetic_translation", "kinetic_rotation", "strain", "potential",
                     "dissipated_viscous", "dissipated_friction", "dissipated_local",
                     "dissipated_bond", "wall_work", "deactivated", "ledger_total"});
  columns_.push_back("contacts");
  if (!sim.bonds().i.empty())
    columns_.insert(columns_.end(), {"bonds_intact", "cracks_tensile", "cracks_shear"});
  for (const auto& w : sim.walls()) {
    for (const char* q :
         {"_fx", "_fy", "_fz", "_normal_force", "_stress", "_x", "_y", "_z", "_radius"})
      columns_.push_back("wall_" + w.name + q);
  }
  if (const FluidNetwork* f = sim.fluid()) { // 2D hydraulic runs (docs/OUTPUTS.md)
    if (f->bore_domain() >= 0) columns_.push_back("injection_pressure");
    columns_.insert(columns_.end(), {"injected_volume", "fluid_stored_volume", "fluid_mass_error",
                                     "fluid_substeps", "fluid_work"});
  }
  for (auto* p : probes_)
    p->columns(columns_);
  for (std::size_t c = 0; c < columns_.size(); ++c)
    std::fprintf(f_, c ? ",%s" : "%s", columns_[c].c_str());
  std::fprintf(f_, "\n");
  std::fflush(f_);
}

HistoryWriter::~HistoryWriter() {
  if (f_) std::fclose(f_);
}

void HistoryWriter::write(const Simulation& sim) {
  row_.clear();
  row_ = {double(sim.steps()), sim.ledger_time()};
  if (sim.ledger_on()) {
    const Ledger L = sim.ledger();
    row_.insert(row_.end(), {L.kinetic_translation, L.kinetic_rotation, L.strain, L.potential,
                             L.dissipated_viscous, L.dissipated_friction, L.dissipated_local,
                             L.dissipated_bond, L.wall_work, L.deactivated, L.total()});
  }
  row_.push_back(double(sim.touching_contacts()));
  if (!sim.bonds().i.empty()) {
    double tensile = 0;
    for (const auto& c : sim.cracks())
      tensile += c.mode == BreakMode::Tensile;
    row_.insert(row_.end(), {double(sim.bonds().intact_count()), tensile,
                             double(sim.cracks().size()) - tensile});
  }
  for (const auto& w : sim.walls()) {
    row_.insert(row_.end(), {w.force.x, w.force.y, w.force.z, w.normal_force, w.stress(), w.point.x,
                             w.point.y, w.point.z, w.radius});
  }
  if (const FluidNetwork* f = sim.fluid()) {
    if (f->bore_domain() >= 0) row_.push_back(f->bore_pressure());
    const FluidBalance& b = f->balance();
    row_.insert(row_.end(),
                {b.injected, b.stored, b.mass_error(), double(f->substep_stats().last), f->work()});
  }
  for (auto* p : probes_)
    p->values(sim, row_);
  std::fprintf(f_, "%.0f", row_[0]);
  for (std::size_t c = 1; c < row_.size(); ++c)
    std::fprintf(f_, ",%.10g", row_[c]);
  std::fprintf(f_, "\n");
  std::fflush(f_);
  ++rows_;
}

} // namespace rl
