// Files of a block directory (read later by the rockfall lab):
//   coefficients.json  degree, kind, basis convention, a_nm
//   block.json         volume, centroid, inertia per unit density, principal moments (body frame)
//   *_spheres.csv      x,y,z,radius in the body frame, metres
#pragma once

#include "geometry/fill/body.hpp"
#include "geometry/mesh/mass.hpp"
#include "geometry/sh/model.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rl::geom {

// States the basis so the file is self-describing.
extern const char* const kShBasisConvention;

nlohmann::json coefficients_json(const ShModel& s);
void write_coefficients(const ShModel& s, const std::string& path,
                        const nlohmann::json& extra = {});
// Throws GeometryError naming the file on a missing file, bad JSON or inconsistent content.
ShModel read_coefficients(const std::string& path);

void write_spheres_csv(const std::vector<Sphere>& spheres, const std::string& path);
void write_json(const nlohmann::json& j, const std::string& path);

nlohmann::json to_json(const Eigen::Vector3d& v);
nlohmann::json to_json(const Eigen::Matrix3d& m);

} // namespace rl::geom
