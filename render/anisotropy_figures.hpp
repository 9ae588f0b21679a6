// The figures of an anisotropy sweep directory (`rocklab anisotropy ... --out DIR`,
// docs/ANISOTROPY.md): plots of the peak deviator against the bedding angle for each sigma_3
// (thesis Fig. II.11) and each sigma_2 (Fig. II.21), K1 and K2 against sigma_3 (Fig. II.12) and
// sigma_2 (Fig. II.22), E(theta) with the Saint-Venant estimate (Fig. II.9a), the crack classes
// against theta (Fig. II.14); and per test of the chosen confinements, at the end of the test: the
// crack map in the four classes (Fig. II.15), the displacement on the central x-z section (Fig.
// II.18) and the localisation coefficient F_coe on it (Eq. II.11, Fig. II.19). Reads the sweep's
// summary.json and each test directory's files only.
#pragma once

#include "render/backend/render_context.hpp"

#include <string>
#include <vector>

namespace rl::render {

struct AnisotropyFigureOptions {
  int width = 1280, height = 720;
  Backend backend = Backend::Auto;
  bool maps = true; // the per-test pictures (crack, displacement, F_coe maps)
  // Confinements (Pa) whose tests get maps; empty: the lowest and the one nearest 40 MPa (the
  // thesis' 1 and 40 MPa figures), and every true triaxial test at the highest sigma_2.
  std::vector<double> map_sigma3;
  // F_coe colour: "f_coe_p99" (the jump over its 99th percentile, clipped at 1: one loose grain
  // does not wash the map out) or "f_coe" (Eq. II.11 as printed, over the maximum).
  std::string f_coe_array = "f_coe_p99";
};

// Writes DIR/figures/*.png; returns the files written. Throws naming the file on bad input.
std::vector<std::string> anisotropy_figures(const std::string& sweep_dir,
                                            const AnisotropyFigureOptions& options);

// Whether `dir` is an anisotropy sweep directory (its summary.json says "lab": "anisotropy").
bool is_anisotropy_sweep(const std::string& dir);

} // namespace rl::render
