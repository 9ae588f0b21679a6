#include "lab/anisotropy.hpp"

#include "core/simulation.hpp"
#include "record/vtu_writer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace rl {

nlohmann::json CrackClasses::to_json() const {
  return {{"tensile_joint", tensile_joint},
          {"shear_joint", shear_joint},
          {"tensile_matrix", tensile_matrix},
          {"shear_matrix", shear_matrix},
          {"total", total()},
          {"joint_share", joint_share()},
          {"tensile_share", tensile_share()}};
}

CrackClasses classify_cracks(const std::vector<Crack>& cracks, std::size_t from) {
  CrackClasses k;
  for (std::size_t n = from; n < cracks.size(); ++n) {
    const Crack& c = cracks[n];
    const bool tensile = c.mode == BreakMode::Tensile;
    if (c.family == BondFamily::Joint)
      ++(tensile ? k.tensile_joint : k.shear_joint);
    else
      ++(tensile ? k.tensile_matrix : k.shear_matrix);
  }
  return k;
}

nlohmann::json StrengthAnisotropy::to_json() const {
  return {{"K1", k1},
          {"K2", k2},
          {"q_max", q_max},
          {"q_min", q_min},
          {"theta_max", theta_max},
          {"theta_min", theta_min},
          {"theta_min_fit", theta_min_fit}};
}

StrengthAnisotropy strength_anisotropy(const std::vector<double>& theta,
                                       const std::vector<double>& q) {
  StrengthAnisotropy a;
  if (theta.size() != q.size() || q.empty()) return a;
  const auto [mn, mx] = std::minmax_element(q.begin(), q.end());
  const std::size_t kmin = std::size_t(mn - q.begin()), kmax = std::size_t(mx - q.begin());
  a.q_min = *mn, a.q_max = *mx;
  a.theta_min = a.theta_min_fit = theta[kmin];
  a.theta_max = theta[kmax];
  a.k2 = a.q_min > 0 ? a.q_max / a.q_min : 0;
  double q0 = 0, q90 = 0;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    if (std::abs(theta[k]) < 1e-9) q0 = q[k];
    if (std::abs(theta[k] - 90) < 1e-9) q90 = q[k];
  }
  a.k1 = q0 > 0 && q90 > 0 ? q90 / q0 : 0;
  if (kmin > 0 && kmin + 1 < q.size()) {
    // Vertex of the parabola through three points (unequal spacing allowed).
    const double x0 = theta[kmin - 1], x1 = theta[kmin], x2 = theta[kmin + 1];
    const double y0 = q[kmin - 1], y1 = q[kmin], y2 = q[kmin + 1];
    const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    const double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    if (A > 0) a.theta_min_fit = std::clamp(-B / (2 * A), x0, x2);
  }
  return a;
}

double saint_venant_modulus(double e0, double e90, double theta_deg) {
  const double t = theta_deg * std::numbers::pi / 180, c = std::cos(t), s = std::sin(t);
  return 1.0 / (c * c / e0 + s * s / e90);
}

DisplacementJumps displacement_jumps(const BondList& b, const std::vector<Vec3>& from,
                                     const std::vector<Vec3>& to) {
  DisplacementJumps d;
  const std::size_t n = b.size();
  d.i = b.i, d.j = b.j, d.family = b.family, d.intact = b.intact;
  d.jump.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = b.i[k], j = b.j[k];
    d.jump[k] = norm((to[j] - to[i]) - (from[j] - from[i]));
  }
  if (n == 0) return d;
  std::vector<double> s = d.jump;
  std::sort(s.begin(), s.end());
  d.max = s.back();
  // Nearest-rank percentiles.
  auto pct = [&](double p) {
    return s[std::min(n - 1, std::size_t(std::ceil(p * double(n))) - 1)];
  };
  d.p99 = pct(0.99);
  d.median = pct(0.5);
  double sum = 0;
  for (double x : s)
    sum += x;
  d.mean = sum / double(n);
  return d;
}

std::vector<double> DisplacementJumps::particle_max(std::size_t particles, bool over_p99) const {
  std::vector<double> m(particles, 0.0);
  for (std::size_t k = 0; k < size(); ++k) {
    const double f = over_p99 ? f_coe_p99(k) : f_coe(k);
    m[i[k]] = std::max(m[i[k]], f);
    m[j[k]] = std::max(m[j[k]], f);
  }
  return m;
}

double DisplacementJumps::joint_to_matrix() const {
  double sj = 0, sm = 0;
  std::size_t nj = 0, nm = 0;
  for (std::size_t k = 0; k < size(); ++k)
    if (family[k] == BondFamily::Joint)
      sj += jump[k], ++nj;
    else
      sm += jump[k], ++nm;
  return nj && nm && sm > 0 ? (sj / double(nj)) / (sm / double(nm)) : 0;
}

nlohmann::json DisplacementJumps::to_json() const {
  std::size_t above_half = 0;
  for (std::size_t k = 0; k < size(); ++k)
    above_half += f_coe_p99(k) >= 0.5;
  return {{"pairs", size()},
          {"max_jump", max},
          {"p99_jump", p99},
          {"median_jump", median},
          {"mean_jump", mean},
          {"p99_over_max", max > 0 ? p99 / max : 0.0},
          {"pairs_above_half_p99", above_half},
          {"joint_to_matrix_mean_jump", joint_to_matrix()}};
}

namespace {
void intact_by_family(const BondList& b, std::size_t& joints, std::size_t& matrix) {
  joints = matrix = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.intact[k]) ++(b.family[k] == BondFamily::Joint ? joints : matrix);
}
} // namespace

void AnisotropyObserver::on_start(const Simulation& sim) {
  start_pos_ = peak_pos_ = sim.particles().pos;
  seen_records_ = 0;
  best_q_ = -1e300;
  cracks0_ = sim.cracks().size();
  intact_by_family(sim.bonds(), joints0_, matrix0_);
  done_ = false;
}

void AnisotropyObserver::on_step(const Simulation& sim) {
  if (!loading_ || !f_coe_) return;
  const auto& rec = loading_->records();
  if (rec.size() == seen_records_) return;
  seen_records_ = rec.size();
  // The loading's peak (PeakStop) is the first record of the largest q: keep the positions
  // there (compression paths: q > 0 in the loading direction).
  if (rec.back().q > best_q_) {
    best_q_ = rec.back().q;
    peak_eps_ = rec.back().eps_a;
    peak_pos_ = sim.particles().pos;
  }
}

void AnisotropyObserver::finish(const Simulation& sim) const {
  if (done_) return;
  classes_ = classify_cracks(sim.cracks(), cracks0_);
  intact_by_family(sim.bonds(), joints1_, matrix1_);
  if (f_coe_) {
    jumps_ = displacement_jumps(sim.bonds(), peak_pos_, sim.particles().pos);
    if (!out_dir_.empty()) write_files(sim);
  }
  done_ = true;
}

nlohmann::json AnisotropyObserver::results(const Simulation& sim) const {
  finish(sim);
  nlohmann::json j;
  j["cracks"] = classes_.to_json();
  j["intact_bonds"] = {{"joint_start", joints0_},
                       {"joint_end", joints1_},
                       {"matrix_start", matrix0_},
                       {"matrix_end", matrix1_}};
  // Every crack of the loading is one bond lost, in its own family (ch. II Sect. 5.1 classes).
  j["cracks_equal_intact_loss"] =
      classes_.joint() == joints0_ - joints1_ && classes_.matrix() == matrix0_ - matrix1_;
  if (!f_coe_) return j;
  const double eps_end =
      loading_ && !loading_->records().empty() ? loading_->records().back().eps_a : 0;
  nlohmann::json f = jumps_.to_json();
  f["interval"] = {{"from", "peak"},
                   {"to", "end of the test"},
                   {"axial_strain_from", peak_eps_},
                   {"axial_strain_to", eps_end}};
  if (!out_dir_.empty()) f["files"] = {"fcoe.vtu", "fcoe_pairs.vtp"};
  j["f_coe"] = f;
  return j;
}

void AnisotropyObserver::write_files(const Simulation& sim) const {
  namespace fs = std::filesystem;
  const auto& P = sim.particles();
  const std::size_t n = P.size();
  std::vector<double> pos, u, upost;
  pos.reserve(3 * n), u.reserve(3 * n), upost.reserve(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 a = P.pos[k] - start_pos_[k], b = P.pos[k] - peak_pos_[k];
    pos.insert(pos.end(), {P.pos[k].x, P.pos[k].y, P.pos[k].z});
    u.insert(u.end(), {a.x, a.y, a.z});
    upost.insert(upost.end(), {b.x, b.y, b.z});
  }
  write_points_vtu((fs::path(out_dir_) / "fcoe.vtu").string(), sim.time(), pos, P.id, P.radius,
                   {{"displacement", 3, u},
                    {"displacement_post_peak", 3, upost},
                    {"f_coe", 1, jumps_.particle_max(n, false)},
                    {"f_coe_p99", 1, jumps_.particle_max(n, true)}});
  const std::size_t m = jumps_.size();
  std::vector<double> f(m), f99(m), fam(m), intact(m);
  for (std::size_t k = 0; k < m; ++k) {
    f[k] = jumps_.f_coe(k);
    f99[k] = jumps_.f_coe_p99(k);
    fam[k] = jumps_.family[k] == BondFamily::Joint ? 1 : 0;
    intact[k] = jumps_.intact[k];
  }
  write_lines_vtp((fs::path(out_dir_) / "fcoe_pairs.vtp").string(), sim.time(), pos, jumps_.i,
                  jumps_.j,
                  {{"jump", 1, jumps_.jump},
                   {"f_coe", 1, f},
                   {"f_coe_p99", 1, f99},
                   {"family", 1, fam},
                   {"intact", 1, intact}});
}

} // namespace rl
