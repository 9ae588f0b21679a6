// The injection lab on real (reduced) disc specimens with a borehole: the fluid forces on the
// lab's own specimen (uniform pressure, bore ring), Lame around a sealed pressurised bore with
// unbreakable bonds and no far stress (spec §5.9), the fracture geometry of a crack set. The
// thesis's trends (spec §5.10) are in test_injection_trends.cpp.
#include "disc_fixtures.hpp"

#include "core/simulation.hpp"
#include "fluid/fluid_network.hpp"
#include "lab/equilibrium.hpp"
#include "lab/fracture_geometry.hpp"
#include "lab/injection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace rl;

namespace {

// The scene of the lab (triaxial_scene builds any specimen's bonded scene) without walls.
Simulation free_specimen(const Specimen& s, const BondParams& b) {
  TriaxialSpec t;
  t.bond = b;
  t.path = TriaxialPath::Uniaxial;
  t.threads = 1;
  Scene sc = triaxial_scene(s, t);
  sc.walls.clear();
  return Simulation(std::move(sc));
}

} // namespace

// On the lab's specimen, consolidated at 20:20 MPa: every domain at the same pressure pushes no
// interior grain (each is closed by its faces), and the bore domain alone pushes its ring with
// p x its perimeter (each grain with p x its exposed chord), the net force bounded by p x the
// overlaps and gaps along the face.
TEST(Injection, FluidForcesOnTheLabSpecimen) {
  const Specimen& s = disc_test::bored_specimen();
  InjectionSpec spec = disc_test::base_injection(20e6, 20e6);
  TriaxialSpec t = spec.lab;
  t.sigma3 = 20e6;
  Simulation sim(triaxial_scene(s, t));
  consolidate_biaxial(sim, spec);
  FluidSpec f;
  f.viscosity = 1e12; // sealed: no flow during the one step
  f.bore = Bore{s.bore_centre, s.bore_radius};
  f.impermeable = impermeable_band(sim.particles(), 5e-3);
  sim.start_fluid(f);
  FluidNetwork& net = *sim.fluid();
  const double p = 10e6;
  // Held pressures: the step's small volume changes (the walls keep servoing) do not move them.
  for (std::size_t d = 0; d < net.domains(); ++d)
    net.hold_pressure(d, p);
  sim.step();
  // Interior grains: every domain around them pressurised (not on the band, not on the outer
  // face): their net fluid force vanishes against p x their diameter.
  std::vector<int> corners(sim.particles().size(), 0), inside(sim.particles().size(), 0);
  for (std::size_t d = 0; d < net.domains(); ++d)
    for (auto c = net.domain_corners()[d]; c < net.domain_corners()[d + 1]; ++c)
      ++corners[net.corner_vertex()[c]];
  double worst = 0;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const Vec3 x = sim.particles().pos[i];
    const bool deep = std::abs(x.x - s.centre.x) < s.half_x - 12e-3 &&
                      std::abs(x.y - s.centre.y) < s.half_y - 12e-3 && !s.lines_bore(i) &&
                      norm(x - s.bore_centre) > s.bore_radius + 4e-3;
    if (!deep || corners[i] == 0) continue;
    // A grain all of whose contacts bound pressurised faces: the contact graph around it closes.
    worst = std::max(worst, norm(net.fluid_force(i)) / (p * 2 * sim.particles().radius[i]));
    ++checked;
  }
  EXPECT_GT(checked, 500u);
  EXPECT_LT(worst, 1e-9);
  // The bore alone. Each grain on the bore face takes the exact resultant of p on its exposed
  // arc: p x the chord r_i |u_in - u_out| between the points of its circle towards its two face
  // neighbours (u: unit vectors along the face's edges), pointing inwards. Those chords close
  // the face only where neighbours just touch: the piece |d_ij - r_i - r_j| of each edge (the
  // overlap or gap between the two arcs' ends) carries no fluid, so the net force on the ring is
  // bounded by p x the sum of those pieces (zero for touching grains). In all, sum |F| is p x the
  // bore's perimeter: about 2 pi (r_b + R_min), the circle through the lining's centres.
  for (std::size_t d = 0; d < net.domains(); ++d)
    net.hold_pressure(d, 0);
  const auto bore = std::size_t(net.bore_domain());
  net.hold_pressure(bore, p);
  sim.step();
  const auto& P = sim.particles();
  double sum = 0, chords = 0, unpushed = 0;
  Vec3 net_f;
  for (std::size_t i = 0; i < P.size(); ++i) {
    sum += norm(net.fluid_force(i));
    net_f += net.fluid_force(i);
  }
  const auto c0 = net.domain_corners()[bore], c1 = net.domain_corners()[bore + 1];
  std::size_t lining_corners = 0;
  for (auto c = c0; c < c1; ++c) {
    const auto i = net.corner_vertex()[c];
    const auto prev = net.corner_vertex()[c == c0 ? c1 - 1 : c - 1];
    const auto next = net.corner_vertex()[c + 1 == c1 ? c0 : c + 1];
    const Vec3 a = P.pos[prev] - P.pos[i], b = P.pos[next] - P.pos[i];
    chords += P.radius[i] * norm(a / norm(a) - b / norm(b));
    unpushed += std::abs(norm(P.pos[next] - P.pos[i]) - P.radius[i] - P.radius[next]);
    lining_corners += s.lines_bore(i) ? 1 : 0;
  }
  const double circle = 2 * std::numbers::pi * (s.bore_radius + s.lining_radius);
  std::printf("bore face: %u corners (%zu of the %zu lining discs), sum |F| = %.6g N, p x chords "
              "= %.6g N, p x 2 pi (r_b + R_min) = %.6g N, |net| = %.3g N (bound %.3g N)\n",
              unsigned(c1 - c0), lining_corners, s.lining, sum, p * chords, p * circle, norm(net_f),
              p * unpushed);
  EXPECT_NEAR(sum / (p * chords), 1.0, 1e-6); // the positions after the step: moved by v dt
  EXPECT_NEAR(sum / (p * circle), 1.0, 0.05);
  EXPECT_LE(norm(net_f), p * unpushed * 1.01);
  EXPECT_GE(lining_corners, s.lining * 3 / 4); // the face is the lined bore
}

// Lame around a sealed bore held at p, unbreakable bonds, no walls (no far stress): the ring
// averages of the grains' stress (sum of branch x contact force over the annulus area) follow the
// thick cylinder of outer radius the specimen's half width and inner radius a, the circle on
// which p pushes as hard as it pushes the lining (2 pi a p = N p 2 R cos(pi/N): a = 8.2 mm for
// the 7.5 mm bore), within 20 %.
TEST(Injection, LameAroundASealedPressurisedBore) {
  const Specimen& s = disc_test::bored_specimen();
  BondParams b = disc_test::calibrated_bond();
  b.phi_nt = b.phi_s = 1e30; // unbreakable
  Simulation sim = free_specimen(s, b);
  FluidSpec f;
  f.viscosity = 1e12; // sealed
  f.bore = Bore{s.bore_centre, s.bore_radius};
  sim.start_fluid(f);
  FluidNetwork& net = *sim.fluid();
  const double p = 20e6;
  net.hold_pressure(std::size_t(net.bore_domain()), p);
  // To static equilibrium (the local damping's quasi-static state), not a fixed step count: the
  // fluid's pore stiffness can lower the time step.
  std::uint64_t steps = 0;
  double unbalanced = 1;
  for (; steps < 200000 && unbalanced > 2e-3; steps += 2000) {
    sim.run_steps(2000);
    unbalanced = unbalanced_force_ratio(sim);
  }
  std::printf("equilibrium after %llu steps (dt %.3g s): unbalanced force ratio %.2g\n",
              (unsigned long long)steps, sim.dt(), unbalanced);
  EXPECT_LT(unbalanced, 2e-3);
  const auto& P = sim.particles();
  const Vec3 c = s.bore_centre;
  const double N = double(s.lining);
  const double a = N * s.lining_radius * std::cos(std::numbers::pi / N) / std::numbers::pi;
  const double B = std::min(s.half_x, s.half_y);
  struct Ring {
    double r0, r1, srr = 0, stt = 0;
  };
  // Rings from two grain diameters beyond the lining's outer edge (9.5 mm): a ring average over
  // the first two grain layers is no continuum stress (11-16 mm gives 0.69 of Lame's sigma_r,
  // docs/HYDROFRAC.md).
  std::vector<Ring> rings{{15e-3, 21e-3}, {21e-3, 28e-3}, {28e-3, 36e-3}};
  // Branch (centre to contact point) x force on the grain, compression positive, rotated to the
  // grain's polar frame about the bore.
  auto add = [&](std::size_t i, const Vec3& n_ij, const Vec3& f_on_i) {
    const Vec3 d = P.pos[i] - c;
    const double r = std::hypot(d.x, d.y);
    for (auto& g : rings) {
      if (r < g.r0 || r >= g.r1) continue;
      const Vec3 er{d.x / r, d.y / r, 0}, et{-d.y / r, d.x / r, 0};
      const Vec3 l = n_ij * P.radius[i];
      g.srr -= dot(l, er) * dot(f_on_i, er);
      g.stt -= dot(l, et) * dot(f_on_i, et);
    }
  };
  const auto& C = sim.contacts();
  for (std::size_t k = 0; k < C.size(); ++k) {
    if (!C.touching[k] || C.bonded[k]) continue;
    const auto i = C.i[k], j = C.j[k];
    const Vec3 n = (P.pos[j] - P.pos[i]) / norm(P.pos[j] - P.pos[i]);
    add(j, -n, C.force[k]);
    add(i, n, -C.force[k]);
  }
  const auto& B_ = sim.bonds();
  for (std::size_t k = 0; k < B_.size(); ++k) {
    const auto i = B_.i[k], j = B_.j[k];
    const Vec3 n = (P.pos[j] - P.pos[i]) / norm(P.pos[j] - P.pos[i]);
    add(j, -n, B_.force[k]);
    add(i, n, -B_.force[k]);
  }
  for (const auto& g : rings) {
    const double area = std::numbers::pi * (g.r1 * g.r1 - g.r0 * g.r0);
    // Thick cylinder, mean over the ring's area of p a^2/(B^2 - a^2) (B^2/r^2 -+ 1).
    const double k = p * a * a / (B * B - a * a);
    const double mean_inv_r2 = 2 * std::log(g.r1 / g.r0) / (g.r1 * g.r1 - g.r0 * g.r0);
    const double srr = k * (B * B * mean_inv_r2 - 1), stt = -k * (B * B * mean_inv_r2 + 1);
    std::printf("ring %.0f-%.0f mm: sigma_r %.3f MPa (Lame %.3f), sigma_theta %.3f MPa (Lame "
                "%.3f)\n",
                g.r0 * 1e3, g.r1 * 1e3, g.srr / area / 1e6, srr / 1e6, g.stt / area / 1e6,
                stt / 1e6);
    EXPECT_NEAR(g.srr / area / srr, 1.0, 0.2);
    EXPECT_NEAR(g.stt / area / stt, 1.0, 0.2);
  }
}

TEST(FractureGeometry, AxisAndWingsOfAStraightFracture) {
  // Cracks along x through the centre: segments along x (bond normals along y), two wings.
  std::vector<Crack> cracks;
  for (int k = -20; k <= 20; ++k) {
    Crack c{};
    c.point = {k * 2e-3, (k % 2) * 0.3e-3, 0};
    c.normal = {0.2 * ((k + 30) % 3 - 1), 1, 0}; // tilts of -0.2, 0, 0.2 in turn
    c.normal = c.normal / norm(c.normal);
    cracks.push_back(c);
  }
  const FractureGeometry g = fracture_geometry(cracks, 0, {}, 5e-3);
  EXPECT_LT(axis_angle_between(g.segment_axis_deg, 0), 5.0);
  EXPECT_LT(axis_angle_between(g.points_axis_deg, 0), 2.0);
  EXPECT_EQ(g.wings, 2u);
  EXPECT_NEAR(g.extent, 0.04, 1e-3);
  EXPECT_NEAR(axis_angle_between(170, 5), 15, 1e-12);
}
