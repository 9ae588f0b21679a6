// The [bond] table of the lab scenarios (triaxial, hydrofrac): the bond model, its stiffness
// (kn/ks or E_c/k_r, Eq. 6) and strengths (forces or sigma_c/tau_c, Eq. 7), every key checked
// (lab_toml::Table). Each lab gives its thesis table's values as the defaults.
#pragma once

#include "lab/triaxial.hpp"
#include "scenario/lab_toml_table.hpp"

namespace rl {

// Fills ts.model and ts.bond from the table; `mean_radius` is R of Eqs. 6-7 (the grades' mean).
// `defaults`: kn, the ratio ks/kn (ks given alone overrides it), strengths, frictions, phi_ncr,
// tan_phi_r.
void read_bond_table(lab_toml::Table& t, TriaxialSpec& ts, double mean_radius,
                     const BondParams& defaults);
// The same for any bond table ([bond], or a lab's [matrix] / [joint]): `model` defaults to its
// value on entry; damping, residual and the parallel bond keys also default to `defaults`'.
// Messages name the table (t.where()). Ends with t.finish().
void read_bond_table(lab_toml::Table& t, std::string& model, BondParams& b, double mean_radius,
                     const BondParams& defaults);

// R of Eqs. 6-7: the specimen grades' mean radius (by their fractions).
double mean_grade_radius(const SpecimenSpec& sp);

// Ch. I Table 1 (new bond; tan_phi1/tan_phi2 read as the text says, docs/TRIAXIAL.md).
BondParams table1_bond_defaults();
// Ch. III Table III.1 as printed (k_n 7.6e8, k_s 5.1e8 N/m; docs/HYDROFRAC.md on why 2D discs of
// unit thickness need a stiffer k_n).
BondParams table_iii1_bond_defaults();

} // namespace rl
