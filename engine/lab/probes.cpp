#include "lab/probes.hpp"

#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rl {

namespace {

using nlohmann::json;

double rel_err(double measured, double expected) {
  return expected != 0 ? (measured - expected) / std::abs(expected) : measured;
}

// ---------------------------------------------------------------------------------------------
class ImpactProbe final : public Probe {
public:
  ImpactProbe(std::size_t a, long b, long wall) : a_(a), b_(b), wall_(wall) {}
  std::string name() const override { return "impact"; }

  void on_start(const Simulation& s) override {
    t_prev_ = s.time();
    gap_prev_ = gap(s);
    vn_prev_ = vn(s);
  }

  void on_step(const Simulation& s) override {
    const double g = gap(s), t = s.time(), v = vn(s);
    if (gap_prev_ > 0 && g <= 0) { // contact begins between the two steps
      t_start_ = t_prev_ + (t - t_prev_) * gap_prev_ / (gap_prev_ - g);
      v_in_ = vn_prev_;
    } else if (gap_prev_ <= 0 && g > 0 && v_in_ != 0) { // contact ends
      const double t_end = t_prev_ + (t - t_prev_) * (-gap_prev_) / (g - gap_prev_);
      if (impacts_.size() < 10000) impacts_.push_back({-v / v_in_, t_end - t_start_, v_in_, v});
      v_in_ = 0;
    }
    t_prev_ = t, gap_prev_ = g, vn_prev_ = v;
  }

  void columns(std::vector<std::string>& c) const override { c.push_back("impact_gap"); }
  void values(const Simulation& s, std::vector<double>& v) const override { v.push_back(gap(s)); }

  json results(const Simulation& s) const override {
    const auto& P = s.particles();
    ContactParams cp;
    double m_eff;
    if (wall_ >= 0) {
      cp = s.walls()[std::size_t(wall_)].contact;
      m_eff = P.mass[a_];
    } else {
      cp = s.contact_params(P.material[a_], P.material[std::size_t(b_)]);
      m_eff = P.mass[a_] * P.mass[std::size_t(b_)] / (P.mass[a_] + P.mass[std::size_t(b_)]);
    }
    // Linear spring-dashpot: c = 2 zeta sqrt(k m*), so zeta is the damping ratio beta_n.
    const double zeta = cp.beta_n;
    const double e = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    const double tc = std::numbers::pi / std::sqrt(cp.kn / m_eff * (1 - zeta * zeta));
    json r;
    r["impacts"] = impacts_.size();
    r["analytic"] = {{"restitution", e}, {"contact_duration", tc}, {"damping_ratio", zeta}};
    r["steps_per_contact"] = tc / s.dt();
    if (!impacts_.empty()) {
      const auto& f = impacts_.front();
      r["measured"] = {{"restitution", f.e},
                       {"contact_duration", f.duration},
                       {"approach_velocity", f.v_in},
                       {"rebound_velocity", f.v_out}};
      r["relative_error"] = {{"restitution", rel_err(f.e, e)},
                             {"contact_duration", rel_err(f.duration, tc)}};
      double emin = 1e300, emax = -1e300;
      for (const auto& i : impacts_)
        emin = std::min(emin, i.e), emax = std::max(emax, i.e);
      r["restitution_range"] = {emin, emax};
    }
    return r;
  }

private:
  struct Impact {
    double e, duration, v_in, v_out;
  };
  double gap(const Simulation& s) const {
    const auto& P = s.particles();
    if (wall_ >= 0) return wall_gap(s.walls()[std::size_t(wall_)], P.pos[a_], P.radius[a_]);
    const auto b = std::size_t(b_);
    return norm(P.pos[b] - P.pos[a_]) - P.radius[a_] - P.radius[b];
  }
  // Normal relative velocity, > 0 separating (half-step velocities: exact in free flight).
  double vn(const Simulation& s) const {
    const auto& P = s.particles();
    if (wall_ >= 0) {
      const Wall& w = s.walls()[std::size_t(wall_)];
      Vec3 n;
      double ov;
      wall_contact(w, P.pos[a_], P.radius[a_], n, ov);
      return dot(P.vel[a_] - w.velocity, n);
    }
    const auto b = std::size_t(b_);
    const Vec3 n = normalized(P.pos[b] - P.pos[a_]);
    return dot(P.vel[b] - P.vel[a_], n);
  }
  std::size_t a_;
  long b_, wall_;
  double t_prev_ = 0, gap_prev_ = 0, vn_prev_ = 0, t_start_ = 0, v_in_ = 0;
  std::vector<Impact> impacts_;
};

// ---------------------------------------------------------------------------------------------
class RollingProbe final : public Probe {
public:
  RollingProbe(std::size_t p, std::size_t w) : p_(p), w_(w) {}
  std::string name() const override { return "rolling"; }

  void on_start(const Simulation& s) override {
    const Vec3 n = s.walls()[w_].normal;
    const Vec3 v = s.particles().vel[p_];
    v0_ = norm(v - n * dot(v, n));
    dir_ = normalized(slip(s));
    prev_ = {s.time(), dot(slip(s), dir_), v0_};
  }

  void on_step(const Simulation& s) override {
    if (t_roll_ >= 0) return;
    const Vec3 n = s.walls()[w_].normal;
    const Vec3 v = s.velocity(p_);
    Sample now{s.time() - s.dt(), dot(slip(s), dir_), norm(v - n * dot(v, n))};
    if (now.slip <= 0) { // the slip velocity crosses zero between the two samples
      const double f = prev_.slip / (prev_.slip - now.slip);
      t_roll_ = prev_.t + f * (now.t - prev_.t);
      v_roll_ = prev_.speed + f * (now.speed - prev_.speed);
    }
    prev_ = now;
  }

  json results(const Simulation& s) const override {
    const Wall& w = s.walls()[w_];
    const double mu = w.contact.mu;
    const double g = -dot(s.scene().options.gravity, w.normal);
    const double t_an = 2 * v0_ / (7 * mu * g), v_an = 5 * v0_ / 7;
    json r;
    r["initial_speed"] = v0_;
    r["analytic"] = {{"rolling_time", t_an}, {"rolling_speed", v_an}};
    if (t_roll_ >= 0) {
      r["measured"] = {{"rolling_time", t_roll_}, {"rolling_speed", v_roll_}};
      r["relative_error"] = {{"rolling_time", rel_err(t_roll_, t_an)},
                             {"rolling_speed", rel_err(v_roll_, v_an)}};
    } else {
      r["measured"] = nullptr;
      r["note"] = "the sphere did not start rolling within the run";
    }
    return r;
  }

private:
  struct Sample {
    double t, slip, speed;
  };
  // Velocity of the contact point relative to the plane, synchronised to the force time.
  Vec3 slip(const Simulation& s) const {
    const Vec3 n = s.walls()[w_].normal;
    const double r = s.particles().radius[p_];
    Vec3 v = s.velocity(p_) + cross(s.angular_velocity(p_), n * (-r));
    return v - n * dot(v, n);
  }
  std::size_t p_, w_;
  double v0_ = 0;
  Vec3 dir_;
  Sample prev_{};
  double t_roll_ = -1, v_roll_ = 0;
};

// ---------------------------------------------------------------------------------------------
class InclineProbe final : public Probe {
public:
  InclineProbe(std::size_t p, std::size_t w, double settle) : p_(p), w_(w), settle_(settle) {}
  std::string name() const override { return "incline"; }

  void on_step(const Simulation& s) override {
    const double t = s.time() - s.dt();
    if (t < settle_) return;
    const Vec3 dir = downslope(s);
    const double v = dot(s.velocity(p_), dir);
    n_ += 1, st_ += t, sv_ += v, stt_ += t * t, stv_ += t * v;
    // Sliding = the wall contact sits on its Coulomb limit |F_s| = mu F_n.
    const auto& W = s.wall_contacts()[w_];
    const auto it = std::lower_bound(W.particle.begin(), W.particle.end(), std::uint32_t(p_));
    if (it != W.particle.end() && *it == p_) {
      const std::size_t c = std::size_t(it - W.particle.begin());
      const double limit = s.walls()[w_].contact.mu * W.fn[c];
      steps_ += 1;
      if (W.touching[c] && norm(W.history[c].shear) >= limit * (1 - 1e-9)) sliding_ += 1;
    }
  }

  json results(const Simulation& s) const override {
    const Wall& w = s.walls()[w_];
    const Vec3 g = s.scene().options.gravity;
    const double gm = norm(g);
    const double cos_t = -dot(g, w.normal) / gm;
    const double theta = std::acos(std::clamp(cos_t, -1.0, 1.0));
    const double mu = w.contact.mu;
    const bool rolls = mu >= 2.0 / 7.0 * std::tan(theta);
    const double a_an =
        rolls ? 5.0 / 7.0 * gm * std::sin(theta) : gm * (std::sin(theta) - mu * cos_t);
    json r;
    r["theta_deg"] = theta * 180 / std::numbers::pi;
    r["friction"] = mu;
    r["analytic"] = {{"regime", rolls ? "rolling" : "sliding"}, {"acceleration", a_an}};
    if (n_ > 2) {
      const double a = (n_ * stv_ - st_ * sv_) / (n_ * stt_ - st_ * st_);
      const double share = steps_ > 0 ? sliding_ / steps_ : 0;
      r["measured"] = {{"regime", share > 0.5 ? "sliding" : "rolling"},
                       {"acceleration", a},
                       {"sliding_share", share}};
      r["relative_error"] = {{"acceleration", rel_err(a, a_an)}};
    }
    return r;
  }

private:
  Vec3 downslope(const Simulation& s) const {
    const Vec3 n = s.walls()[w_].normal, g = s.scene().options.gravity;
    return normalized(g - n * dot(g, n));
  }
  std::size_t p_, w_;
  double settle_;
  double n_ = 0, st_ = 0, sv_ = 0, stt_ = 0, stv_ = 0, steps_ = 0, sliding_ = 0;
};

// ---------------------------------------------------------------------------------------------
class SettleProbe final : public Probe {
public:
  SettleProbe(std::size_t floor, double ke, double t) : floor_(floor), ke_(ke), min_time_(t) {}
  std::string name() const override { return "settle"; }

  void on_step(const Simulation& s) override {
    const auto& P = s.particles();
    const double ke = s.kinetic_energy() / double(std::max<std::size_t>(1, P.size()));
    settled_ = s.time() >= min_time_ && ke < ke_;
  }
  bool wants_stop() const override { return settled_; }
  void columns(std::vector<std::string>& c) const override { c.push_back("floor_load_ratio"); }
  void values(const Simulation& s, std::vector<double>& v) const override { v.push_back(ratio(s)); }

  json results(const Simulation& s) const override {
    json r;
    r["settled"] = settled_;
    r["kinetic_energy_per_particle"] =
        s.kinetic_energy() / double(std::max<std::size_t>(1, s.particles().size()));
    r["kinetic_energy_threshold"] = ke_;
    r["weight"] = weight(s);
    r["measured"] = {{"floor_load", s.walls()[floor_].normal_force},
                     {"floor_load_ratio", ratio(s)}};
    r["analytic"] = {{"floor_load", weight(s)}, {"floor_load_ratio", 1.0}};
    r["relative_error"] = {{"floor_load", ratio(s) - 1}};
    return r;
  }

private:
  double weight(const Simulation& s) const {
    const auto& P = s.particles();
    double m = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (!(P.flags[i] & kFixedTranslation)) m += P.mass[i];
    return m * norm(s.scene().options.gravity);
  }
  double ratio(const Simulation& s) const { return s.walls()[floor_].normal_force / weight(s); }
  std::size_t floor_;
  double ke_, min_time_;
  bool settled_ = false;
};

// ---------------------------------------------------------------------------------------------
class LedgerProbe final : public Probe {
public:
  std::string name() const override { return "energy"; }

  void on_step(const Simulation& s) override {
    const Ledger L = s.ledger();
    const double t = s.ledger_time();
    if (!init_) {
      total0_ = L.total();
      t0_ = t;
      init_ = true;
    }
    const double dev = L.total() - total0_;
    max_dev_ = std::max(max_dev_, std::abs(dev));
    max_ke_ = std::max(max_ke_, L.kinetic());
    n_ += 1, st_ += t, sd_ += dev, stt_ += t * t, std_ += t * dev;
    t1_ = t;
  }
  void columns(std::vector<std::string>& c) const override { c.push_back("energy_closure"); }
  void values(const Simulation& s, std::vector<double>& v) const override {
    v.push_back(init_ && max_ke_ > 0 ? (s.ledger().total() - total0_) / max_ke_ : 0);
  }

  json results(const Simulation&) const override {
    json r;
    const double scale = max_ke_ > 0 ? max_ke_ : 1;
    const double slope = n_ > 2 ? (n_ * std_ - st_ * sd_) / (n_ * stt_ - st_ * st_) : 0;
    r["reference_energy"] = scale;
    r["max_closure_error"] = max_dev_ / scale;
    r["drift_over_run"] = slope * (t1_ - t0_) / scale;
    return r;
  }

private:
  bool init_ = false;
  double total0_ = 0, t0_ = 0, t1_ = 0, max_dev_ = 0, max_ke_ = 0;
  double n_ = 0, st_ = 0, sd_ = 0, stt_ = 0, std_ = 0;
};

} // namespace

std::unique_ptr<Probe> make_impact_probe(std::size_t a, long b, long wall) {
  return std::make_unique<ImpactProbe>(a, b, wall);
}
std::unique_ptr<Probe> make_rolling_probe(std::size_t p, std::size_t w) {
  return std::make_unique<RollingProbe>(p, w);
}
std::unique_ptr<Probe> make_incline_probe(std::size_t p, std::size_t w, double settle) {
  return std::make_unique<InclineProbe>(p, w, settle);
}
std::unique_ptr<Probe> make_settle_probe(std::size_t floor, double ke, double t) {
  return std::make_unique<SettleProbe>(floor, ke, t);
}
std::unique_ptr<Probe> make_ledger_probe() {
  return std::make_unique<LedgerProbe>();
}

} // namespace rl
