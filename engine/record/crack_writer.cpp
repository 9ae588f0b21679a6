#include "record/crack_writer.hpp"

#include "bond/bond_registry.hpp"
#include "core/simulation.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rl {

CrackWriter::CrackWriter(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fprintf(f_, "time,x,y,z,nx,ny,nz,radius,mode,family,model,particle_a,particle_b,fn,fs\n");
  std::fflush(f_);
}

CrackWriter::~CrackWriter() {
  if (f_) std::fclose(f_);
}

void CrackWriter::flush(const Simulation& sim) {
  const auto& cracks = sim.cracks();
  for (; written_ < cracks.size(); ++written_) {
    const Crack& c = cracks[written_];
    std::fprintf(f_, "%.10g,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g,%s,%s,%s,%lld,%lld,%.8g,%.8g\n",
                 c.time, c.point.x, c.point.y, c.point.z, c.normal.x, c.normal.y, c.normal.z,
                 c.radius, c.mode == BreakMode::Tensile ? "tensile" : "shear",
                 c.family == BondFamily::Joint ? "joint" : "matrix",
                 bond_model_name(c.model).c_str(), (long long)c.a, (long long)c.b, c.fn, c.fs);
  }
  std::fflush(f_);
}

} // namespace rl
