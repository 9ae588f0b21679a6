// Materials and the contact parameters derived for each pair of materials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rl {

struct Material {
  std::string name;
  double density = 2650; // kg/m^3
  double kn = 1e6;       // N/m, normal stiffness of a contact between two grains of this material
  double ks = 5e5;       // N/m, shear stiffness
  double friction = 0.5; // mu = tan(phi), Coulomb slip (ch. IV Eq. 3)
  double damping_normal = 0; // alpha_n as a ratio of critical damping (ch. IV Eq. 8)
  double damping_shear = 0;  // alpha_s as a ratio of critical damping (ch. IV Eq. 9)
  std::string contact_model = "linear";
};

// Parameters of one contact, resolved from the two materials (or a material and a wall).
struct ContactParams {
  double kn = 0, ks = 0, mu = 0;
  double beta_n = 0, beta_s = 0; // damping ratios; c = 2 beta sqrt(m* k)
  std::uint8_t model = 0;        // index in the contact-model registry
};

// Two materials in contact: stiffnesses combine in series (the material's k is that of a contact
// between two equal grains, so equal materials give k back), friction is the smaller one,
// damping ratios the mean. The model is the first material's unless they agree.
ContactParams combine(const Material& a, const Material& b, std::uint8_t model);

} // namespace rl
