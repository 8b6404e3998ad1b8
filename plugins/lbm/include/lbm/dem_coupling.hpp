// Coupling of the fluid to a DEM code: the pieces the YADE engine (plugins/yade) and the
// LIGGGHTS fix (plugins/liggghts) share, so that both couple the same way
// (docs/physics.md section 3, "Coupling"). All SI.
//
//  - Sub-cycling: one fluid step every n DEM steps, dt_LBM = n dt_DEM exactly. With n left
//    to be derived, n = round(dx / (c dt_DEM)), at least 1, so that the lattice velocity
//    dx/dt_LBM is the requested c as nearly as whole steps allow.
//  - Velocity averaging: the fluid is given each sphere's linear and angular velocity
//    averaged over the DEM steps since the last fluid step (contact oscillations are
//    faster than a fluid step); the sums are kept by the DEM side, in its own storage.
//  - Force mean: FluidParams::average_forces (the momentum exchange of the last two fluid
//    steps, Ladd 1994), set from the adapters' `averageForces` / `average_forces`.
//  - Buoyancy: the fluid carries no body force, so the pressure it computes is the excess
//    pore pressure; each mobile sphere gets the Archimedes force -rho_f V g instead.
//  - The adapters' option names for faces and collision, checked in one place.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "params.hpp"

namespace lbm {
namespace dem_coupling {

// DEM steps per fluid step for lattice velocity c [m/s]; throws std::invalid_argument.
inline int derived_substeps(double dx, double lattice_velocity, double dt_dem) {
  if (!(lattice_velocity > 0))
    throw std::invalid_argument("lattice velocity = " + std::to_string(lattice_velocity) + " must be > 0 [m/s]");
  if (!(dx > 0) || !(dt_dem > 0)) throw std::invalid_argument("dx and the DEM time step must be > 0");
  return std::max(1, int(std::lround(dx / lattice_velocity / dt_dem)));
}

// Adds one DEM step's velocity v [m/s] and angular velocity w [rad/s] to the sums.
inline void add_motion(double* sum_v, double* sum_w, const double* v, const double* w) {
  for (int a = 0; a < 3; a++) {
    sum_v[a] += v[a];
    sum_w[a] += w[a];
  }
}

// The mean motion over `count` summed DEM steps into v, w; v, w are left as they are
// (the current motion) when count is 0. Returns whether the mean was taken.
inline bool mean_motion(const double* sum_v, const double* sum_w, double count, double* v, double* w) {
  if (!(count > 0)) return false;
  for (int a = 0; a < 3; a++) {
    v[a] = sum_v[a] / count;
    w[a] = sum_w[a] / count;
  }
  return true;
}

// Archimedes force -rho_f (4/3) pi r^3 g [N] on a sphere of radius r [m], gravity g [m/s^2].
inline std::array<double, 3> buoyancy(double rho_f, double r, const double* g) {
  const double m_f = rho_f * 4.0 / 3.0 * M_PI * r * r * r;
  return {{-m_f * g[0], -m_f * g[1], -m_f * g[2]}};
}

// Bottom face by name: "noslip" or "periodic".
inline Face bottom_face(const std::string& name) {
  if (name == "noslip") return Face::no_slip();
  if (name == "periodic") return Face::periodic();
  throw std::invalid_argument("bottom = '" + name + "' must be 'noslip' or 'periodic'");
}

// Top face by name: "pressure" (constant excess pressure 0), "noslip" or "periodic".
inline Face top_face(const std::string& name) {
  if (name == "pressure") return Face::pressure_outlet(0.0);
  if (name == "noslip") return Face::no_slip();
  if (name == "periodic") return Face::periodic();
  throw std::invalid_argument("top = '" + name + "' must be 'pressure', 'noslip' or 'periodic'");
}

// The bottom and top faces by name, checked together: both periodic or neither.
inline std::pair<Face, Face> z_faces(const std::string& bottom, const std::string& top) {
  const Face b = bottom_face(bottom), t = top_face(top);
  if ((top == "periodic") != (bottom == "periodic"))
    throw std::invalid_argument("top and bottom must both be 'periodic' or neither");
  return {b, t};
}

// Set p's bottom and top faces (z_faces).
inline void set_z_faces(FluidParams& p, const std::string& bottom, const std::string& top) {
  const auto f = z_faces(bottom, top);
  p.faces[4] = f.first;
  p.faces[5] = f.second;
}

// Collision operator by name: "TRT" or "BGK".
inline Collision collision(const std::string& name) {
  if (name == "TRT") return Collision::TRT;
  if (name == "BGK") return Collision::BGK;
  throw std::invalid_argument("collision = '" + name + "' must be 'TRT' or 'BGK'");
}

}  // namespace dem_coupling
}  // namespace lbm
