#include "lbm/fluid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "lbm/boundary_moving_wall.hpp"
#include "lbm/boundary_no_slip.hpp"
#include "lbm/boundary_periodic.hpp"
#include "lbm/boundary_pressure.hpp"
#include "lbm/collision_bgk.hpp"
#include "lbm/collision_trt.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/errors.hpp"
#include "lbm/forcing_guo.hpp"
#include "lbm/refill.hpp"
#include "lbm/sphere_boundary.hpp"

namespace lbm {

const char* face_name(int face) {
  static const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  return (face >= 0 && face < 6) ? names[face] : "?";
}
const char* face_type_name(FaceType t) {
  switch (t) {
    case FaceType::Periodic: return "periodic";
    case FaceType::NoSlip: return "no-slip wall";
    case FaceType::MovingWall: return "moving wall";
    case FaceType::Pressure: return "constant pressure";
  }
  return "?";
}

namespace {
std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
void require_positive(const char* name, double v, const char* unit) {
  if (!(std::isfinite(v) && v > 0.0))
    throw ParameterError(std::string(name) + " = " + fmt(v) + " " + unit + " must be finite and > 0");
}
}  // namespace

Fluid::Fluid(const FluidParams& p) : p_(p) {
  validate_and_setup();
  L_.allocate(g_);
  sync_owner_ghosts(L_);
  link_mask_.assign(g_.N, 0u);
  build_faces();
  build_kernel();
}

void Fluid::validate_and_setup() {
  require_positive("dx", p_.dx, "m");
  require_positive("dt", p_.dt, "s");
  require_positive("rho", p_.rho, "kg/m^3");
  require_positive("eta", p_.eta, "Pa s");
  if (!(std::fabs(p_.radius_shift) <= 0.5))
    throw ParameterError("radius_shift = " + fmt(p_.radius_shift) + " dx out of range; allowed: -0.5 .. 0.5 (lattice spacings)");
  units_ = Units(p_.dx, p_.dt, p_.rho);
  // lattice size from lengths (whole number of spacings) or node counts
  int* ns[3] = {&p_.nx, &p_.ny, &p_.nz};
  const double Ls[3] = {p_.Lx, p_.Ly, p_.Lz};
  const char* Ln[3] = {"Lx", "Ly", "Lz"};
  const char* nn[3] = {"nx", "ny", "nz"};
  for (int a = 0; a < 3; ++a) {
    if (Ls[a] != 0.0) {
      if (!(std::isfinite(Ls[a]) && Ls[a] > 0.0))
        throw ParameterError(std::string(Ln[a]) + " = " + fmt(Ls[a]) + " m must be finite and > 0");
      const double ratio = Ls[a] / p_.dx;
      const double n = std::nearbyint(ratio);
      if (n < 1.0 || std::fabs(n * p_.dx - Ls[a]) > 1e-9 * Ls[a])
        throw ParameterError(std::string(Ln[a]) + " = " + fmt(Ls[a]) + " m is not a whole number of lattice spacings: " +
                             Ln[a] + "/dx = " + fmt(ratio) + " (dx = " + fmt(p_.dx) +
                             " m); it must be an integer >= 1 within 1e-9 relative");
      if (n > 1e6) throw ParameterError(std::string(nn[a]) + " = " + fmt(n) + " must be <= 1000000");
      if (*ns[a] != 0 && *ns[a] != int(n))
        throw ParameterError(std::string(nn[a]) + " = " + std::to_string(*ns[a]) + " does not match " + Ln[a] + "/dx = " +
                             fmt(n));
      *ns[a] = int(n);
    }
    if (*ns[a] < 1)
      throw ParameterError(std::string(nn[a]) + " = " + std::to_string(*ns[a]) + " must be >= 1 (or give " + Ln[a] + ")");
  }
  {  // the sphere links hold node indices as 32-bit integers (sphere_boundary.cpp)
    const double padded = double(p_.nx + 2) * double(p_.ny + 2) * double(p_.nz + 2);
    if (padded > 2147483647.0)
      throw ParameterError("nx, ny, nz = " + std::to_string(p_.nx) + ", " + std::to_string(p_.ny) + ", " +
                           std::to_string(p_.nz) + ": (nx+2)(ny+2)(nz+2) = " + fmt(padded) +
                           " nodes must be <= 2^31 - 1");
  }
  tau_ = units_.tau_from_eta(p_.eta);
  if (!(std::isfinite(tau_) && tau_ > 0.5 + 1e-6))
    throw ParameterError("tau = " + fmt(tau_) + " must be > 0.500001 (tau = 3 eta dt/(rho dx^2) + 1/2 with eta=" +
                         fmt(p_.eta) + " Pa s, dt=" + fmt(p_.dt) + " s, rho=" + fmt(p_.rho) + " kg/m^3, dx=" +
                         fmt(p_.dx) + " m)");
  if (p_.collision == Collision::TRT) {
    if (!(std::isfinite(p_.magic) && p_.magic > 0.0))
      throw ParameterError("magic = " + fmt(p_.magic) + " must be finite and > 0 (TRT magic parameter Lambda)");
    omega_minus_ = 1.0 / (p_.magic / (tau_ - 0.5) + 0.5);
  } else {
    omega_minus_ = 1.0 / tau_;
  }
  if (!(std::isfinite(p_.mach_warn) && std::isfinite(p_.mach_abort) && p_.mach_warn > 0 && p_.mach_abort >= p_.mach_warn))
    throw ParameterError("mach_warn = " + fmt(p_.mach_warn) + ", mach_abort = " + fmt(p_.mach_abort) +
                         " must satisfy 0 < mach_warn <= mach_abort");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(p_.body_accel[a]))
      throw ParameterError(std::string("body_accel[") + char('0' + a) + "] = " + fmt(p_.body_accel[a]) +
                           " m/s^2 must be finite");
    accel_lat_[a] = units_.accel_to_lat(p_.body_accel[a]);
  }
  for (int a = 0; a < 3; ++a) {
    const bool lo = p_.faces[2 * a].type == FaceType::Periodic, hi = p_.faces[2 * a + 1].type == FaceType::Periodic;
    if (lo != hi)
      throw ParameterError(std::string("faces ") + face_name(2 * a) + " and " + face_name(2 * a + 1) +
                           ": a periodic face needs a periodic opposite face (got " +
                           face_type_name(p_.faces[2 * a].type) + " / " + face_type_name(p_.faces[2 * a + 1].type) + ")");
  }
  for (int fidx = 0; fidx < 6; ++fidx) {
    const Face& F = p_.faces[fidx];
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(F.velocity[a]))
        throw ParameterError(std::string("face ") + face_name(fidx) + " velocity is not finite");
    if (!std::isfinite(F.pressure)) throw ParameterError(std::string("face ") + face_name(fidx) + " pressure is not finite");
    if (F.type == FaceType::MovingWall) {
      double u2 = 0;
      for (int a = 0; a < 3; ++a)
        if (a != fidx / 2) u2 += std::pow(units_.velocity_to_lat(F.velocity[a]), 2);
      const double ma = std::sqrt(u2) / d3q19::cs;
      if (ma > p_.mach_abort)
        throw ParameterError(std::string("face ") + face_name(fidx) + " wall speed: Mach = " + fmt(ma) + " must be <= " +
                             fmt(p_.mach_abort) + " (|u_t| dt/dx / c_s)");
      if (ma > p_.mach_warn) {
        warnings_.push_back(std::string("lbm: warning: face ") + face_name(fidx) + " wall speed Mach = " + fmt(ma) + " > " +
                            fmt(p_.mach_warn));
        if (!p_.quiet) std::cerr << warnings_.back() << "\n";
      }
    }
    if (F.type == FaceType::Pressure) {
      const double rw = 1.0 + units_.pressure_to_lat(F.pressure) / d3q19::cs2;
      if (!(rw > 0.5 && rw < 1.5))
        throw ParameterError(std::string("face ") + face_name(fidx) + " pressure = " + fmt(F.pressure) +
                             " Pa gives a lattice density " + fmt(rw) + " outside (0.5, 1.5)");
    }
  }
  g_ = Geometry(p_.nx, p_.ny, p_.nz);
  for (int a = 0; a < 3; ++a) g_.periodic[a] = p_.faces[2 * a].type == FaceType::Periodic;
}

void Fluid::build_faces() {
  pre_faces_.clear();
  post_faces_.clear();
  n_periodic_ = 0;
  for (int a = 0; a < 3; ++a)
    if (g_.periodic[a]) {
      pre_faces_.push_back(std::make_unique<PeriodicAxis>(a));
      ++n_periodic_;
    }
  for (int fidx = 0; fidx < 6; ++fidx) {
    const Face& F = p_.faces[fidx];
    const int a = fidx / 2, side = (fidx % 2) ? +1 : -1;
    if (F.type == FaceType::NoSlip) pre_faces_.push_back(std::make_unique<NoSlipFace>(a, side));
    if (F.type == FaceType::MovingWall) {
      double u[3];
      for (int d = 0; d < 3; ++d) u[d] = units_.velocity_to_lat(F.velocity[d]);
      pre_faces_.push_back(std::make_unique<MovingWallFace>(a, side, u));
    }
    if (F.type == FaceType::Pressure) {
      post_faces_.push_back(std::make_unique<PressureFace>(a, side, units_.pressure_to_lat(F.pressure), accel_lat_));
    }
  }
}

void Fluid::build_kernel() {
  kernel_isa();  // an invalid LBM_ISA is reported here, at setup
  // the sphere links: a separate pass over all layers before the pressure faces (default), or
  // with LBM_FUSED_LINKS=1 in the environment inside the kernel's sweep (sphere_boundary.hpp;
  // not faster on the host measured, docs/performance.md), except with a pressure face on x or y
  // (it must see the links of every layer before the kernel; those of the layers next to a z
  // face are taken before the faces anyway, fused_layers)
  const char* env = std::getenv("LBM_FUSED_LINKS");
  bool separate = !(env && std::string(env) == "1");
  bool xy_pressure = false;
  for (int fidx = 0; fidx < 4; ++fidx) xy_pressure = xy_pressure || p_.faces[fidx].type == FaceType::Pressure;
  separate = separate || xy_pressure;
  links_in_sweep_ = fused_layers(g_.nz, separate);
  // per-node links (half-way only): FluidParams::links_per_node, overridden by LBM_PER_NODE_LINKS=1 / 0.
  // Every layer's links in the sweep on the rows being updated, except the layers next to a
  // pressure face on z and all layers with one on x or y (the face must see the links first):
  // those take the separate pass; solid nodes are not updated in any layer.
  const char* pn = std::getenv("LBM_PER_NODE_LINKS");
  bool per_node = p_.links_per_node;
  if (pn && std::string(pn) == "1") per_node = true;
  if (pn && std::string(pn) == "0") per_node = false;
  per_node_requested_ = per_node;
  links_per_node_ = per_node && !p_.interpolated_bb;
  if (links_per_node_) {
    links_in_sweep_.assign(std::size_t(g_.nz), xy_pressure ? 0 : 1);
    if (p_.faces[4].type == FaceType::Pressure) links_in_sweep_[0] = 0;
    if (p_.faces[5].type == FaceType::Pressure) links_in_sweep_[std::size_t(g_.nz - 1)] = 0;
  }
  const bool forced = accel_lat_[0] != 0.0 || accel_lat_[1] != 0.0 || accel_lat_[2] != 0.0;
  ForcingGuo fg;
  fg.ax = accel_lat_[0];
  fg.ay = accel_lat_[1];
  fg.az = accel_lat_[2];
  auto make = [this](auto c, auto frc) {
    kernel_ = [c, frc](Lattice& L, double lim, const FusedLinks* fl, bool skip_solid) {
      return stream_collide(L, c, frc, lim, fl, skip_solid);
    };
  };
  if (p_.collision == Collision::TRT) {
    const CollisionTRT c = CollisionTRT::from_tau(tau_, p_.magic);
    if (forced)
      make(c, fg);
    else
      make(c, ForcingNone{});
  } else {
    const CollisionBGK c = CollisionBGK::from_tau(tau_);
    if (forced)
      make(c, fg);
    else
      make(c, ForcingNone{});
  }
}

void Fluid::set_body_accel(double ax, double ay, double az) {
  const double a[3] = {ax, ay, az};
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(a[d]))
      throw ParameterError(std::string("body_accel[") + char('0' + d) + "] = " + fmt(a[d]) + " m/s^2 must be finite");
  for (int d = 0; d < 3; ++d) {
    p_.body_accel[d] = a[d];
    accel_lat_[d] = units_.accel_to_lat(a[d]);
  }
  build_faces();
  build_kernel();
}

std::string Fluid::startup_log() const {
  std::ostringstream o;
  const double c = units_.lattice_speed();
  o << "lbm: D3Q19, " << (p_.collision == Collision::TRT ? "TRT" : "BGK");
  if (p_.collision == Collision::TRT) o << " (Lambda = " << p_.magic << ", omega- = " << omega_minus_ << ")";
  o << ", Guo forcing, in-place AA streaming (one copy of the populations, " << kPopulationStorage << "), "
    << omp_get_max_threads() << " OpenMP threads, kernel "
    << kernel_isa_name(kernel_isa()) << "\n";
  o << "lbm: lattice " << g_.nx << " x " << g_.ny << " x " << g_.nz << " nodes = " << g_.nx * p_.dx << " x "
    << g_.ny * p_.dx << " x " << g_.nz * p_.dx << " m; dx = " << p_.dx << " m, dt = " << p_.dt
    << " s, lattice speed c = dx/dt = " << c << " m/s\n";
  o << "lbm: tau = " << fmt(tau_) << " (3 eta dt/(rho dx^2) + 1/2; eta = " << p_.eta << " Pa s, rho = " << p_.rho
    << " kg/m^3, nu = " << p_.eta / p_.rho << " m^2/s)\n";
  o << "lbm: faces:";
  for (int f = 0; f < 6; ++f) {
    o << " " << face_name(f) << "=" << face_type_name(p_.faces[f].type);
    if (p_.faces[f].type == FaceType::MovingWall)
      o << "(" << p_.faces[f].velocity[0] << "," << p_.faces[f].velocity[1] << "," << p_.faces[f].velocity[2] << " m/s)";
    if (p_.faces[f].type == FaceType::Pressure) o << "(" << p_.faces[f].pressure << " Pa)";
  }
  o << "\nlbm: body acceleration = (" << p_.body_accel[0] << ", " << p_.body_accel[1] << ", " << p_.body_accel[2]
    << ") m/s^2; sphere links: " << (p_.interpolated_bb ? "linear interpolated bounce-back (BFL)" : "half-way bounce-back")
    << (links_per_node_ ? (std::count(links_in_sweep_.begin(), links_in_sweep_.end(), 1)
                               ? " per node (in the kernel's sweep on the rows it updates; solid nodes not updated)"
                               : " in a separate pass (per-node mode: solid nodes not updated)")
        : std::count(links_in_sweep_.begin(), links_in_sweep_.end(), 1) ? " in the kernel's sweep" : " in a separate pass")
    << (per_node_requested_ && !links_per_node_ ? " (per-node links are half-way only: not used with BFL)" : "")
    << ", refill: equilibrium, particle forces: " << (p_.average_forces ? "mean of the last two steps" : "last step")
    << ", hydrodynamic radius r + " << p_.radius_shift << " dx\n";
  if (!spheres_.empty()) {
    double dmin = 1e300, dmax = 0;
    for (const Sphere& s : spheres_) {
      dmin = std::min(dmin, 2 * s.r);
      dmax = std::max(dmax, 2 * s.r);
    }
    o << "lbm: spheres: " << spheres_.size() << ", d/dx = " << dmin << " .. " << dmax << "\n";
  } else {
    o << "lbm: spheres: none set yet\n";
  }
  if (p_.u_max_expected > 0)
    o << "lbm: expected max Mach = u_max/(c c_s) = " << fmt(units_.velocity_to_lat(p_.u_max_expected) / d3q19::cs)
      << " (u_max = " << p_.u_max_expected << " m/s; warn above " << p_.mach_warn << ", abort above " << p_.mach_abort
      << ")\n";
  else
    o << "lbm: expected max Mach: n/a (u_max_expected not given; warn above " << p_.mach_warn << ", abort above "
      << p_.mach_abort << ")\n";
  return o.str();
}

// ---------------------------------------------------------------- spheres
void Fluid::set_spheres(std::size_t n, const double* x, const double* y, const double* z, const double* r,
                        const double* vx, const double* vy, const double* vz, const double* wx, const double* wy,
                        const double* wz, const std::uint8_t* fixed) {
  if (n > 0 && (!x || !y || !z || !r)) throw ParameterError("set_spheres: x, y, z and r are required");
  SphereSet S(n);
  const double* arrs[10] = {x, y, z, r, vx, vy, vz, wx, wy, wz};
  const char* names[10] = {"x", "y", "z", "r", "vx", "vy", "vz", "wx", "wy", "wz"};
  for (std::size_t s = 0; s < n; ++s) {
    for (int a = 0; a < 10; ++a)
      if (arrs[a] && !std::isfinite(arrs[a][s]))
        throw ParameterError("sphere " + std::to_string(s) + ": " + names[a] + " = " + fmt(arrs[a][s]) +
                             " is not finite");
    Sphere& sp = S[s];
    const double pos[3] = {x[s], y[s], z[s]};
    for (int a = 0; a < 3; ++a) {
      double v = units_.length_to_lat(pos[a]);
      if (g_.periodic[a]) {
        const double L = g_.n(a);
        v = std::fmod(v, L);
        if (v < 0) v += L;
        if (v >= L) v -= L;
      }
      sp.x[a] = v;
    }
    sp.r = units_.length_to_lat(r[s]);
    if (!(sp.r > 0.0)) throw ParameterError("sphere " + std::to_string(s) + ": r = " + fmt(r[s]) + " m must be > 0");
    // Along a non-periodic axis the sphere (its true radius) must lie inside the box, up to a
    // contact overlap with the face of at most half its radius (a soft grain pressed on a
    // wall): a sphere further through a wall or an outlet, or outside, has most of its links
    // to nodes that do not exist and its force would be wrong without any sign of it.
    for (int a = 0; a < 3; ++a) {
      if (g_.periodic[a]) continue;
      const double L = g_.n(a);
      if (sp.x[a] - 0.5 * sp.r < 0.0 || sp.x[a] + 0.5 * sp.r > L)
        throw ParameterError("sphere " + std::to_string(s) + ": " + char('x' + a) + " = " + fmt(pos[a]) + " m, r = " +
                             fmt(r[s]) + " m crosses a non-periodic face of the box by more than r/2; allowed: r/2 <= " +
                             char('x' + a) + " <= " + fmt(L * p_.dx) + " m - r/2");
    }
    sp.r += p_.radius_shift;   // the hydrodynamic radius (params.hpp)
    for (int a = 0; a < 3; ++a)
      if (g_.periodic[a] && 2.0 * sp.r + 2.0 > g_.n(a))
        throw ParameterError("sphere " + std::to_string(s) + ": diameter 2r/dx = " + fmt(2 * sp.r) +
                             " must be < n - 2 = " + std::to_string(g_.n(a) - 2) + " along periodic axis " +
                             char('x' + a));
    sp.v[0] = vx ? units_.velocity_to_lat(vx[s]) : 0.0;
    sp.v[1] = vy ? units_.velocity_to_lat(vy[s]) : 0.0;
    sp.v[2] = vz ? units_.velocity_to_lat(vz[s]) : 0.0;
    sp.w[0] = wx ? units_.angvel_to_lat(wx[s]) : 0.0;
    sp.w[1] = wy ? units_.angvel_to_lat(wy[s]) : 0.0;
    sp.w[2] = wz ? units_.angvel_to_lat(wz[s]) : 0.0;
    sp.fixed = fixed ? fixed[s] != 0 : false;
  }
  bool changed = S.size() != flagged_.size();
  for (std::size_t s = 0; !changed && s < n; ++s) changed = !S[s].same_shape(flagged_[s]);
  spheres_ = std::move(S);
  if (changed) geometry_dirty_ = true;
  if (force_si_.size() != 3 * n) {
    force_si_.assign(3 * n, 0.0);
    torque_si_.assign(3 * n, 0.0);
  }
}

std::size_t Fluid::n_links() const { return count_links(L_, link_mask_); }

void Fluid::update_geometry() {
  const double t0 = omp_get_wtime();
  // The owner field is that of the spheres flag_ref_. A sphere that moved by less than its
  // footprint margin (particle_flagging.hpp) since then has the same footprint: it keeps its
  // reference and is not re-flagged. Nothing else of the flagging depends on where inside its
  // margin a sphere is (the footprints are functions of the positions), so the owner field,
  // the refill and the mass balances are those of a flagging of every moved sphere.
  const std::size_t ns = spheres_.size();
  const bool same_set = flag_ref_.size() == ns && flag_margin_.size() == ns;
  std::vector<int>& refl = flag_moved_;
  refl.clear();
  if (same_set) {
    flag_target_ = flag_ref_;
    for (std::size_t s = 0; s < ns; ++s) {
      const Sphere &a = spheres_[s], &b = flag_ref_[s];
      if (a.same_shape(b)) continue;
      double d2 = 0.0;
      for (int ax = 0; ax < 3; ++ax) {
        double d = a.x[ax] - b.x[ax];
        if (g_.periodic[ax]) d -= g_.n(ax) * std::nearbyint(d / g_.n(ax));
        d2 += d * d;
      }
      if (a.r == b.r && d2 < flag_margin_[s] * flag_margin_[s]) continue;  // footprint unchanged
      flag_target_[s] = a;
      refl.push_back(int(s));
    }
  } else {
    flag_target_ = spheres_;
  }
  uncovered_.clear();
  covered_.clear();
  bool incremental = true;
  if (!same_set || !refl.empty()) {
    incremental = update_flags(L_, flag_ref_, flag_target_, uncovered_, covered_, flag_work_, &flag_margin_);
    // in node order: the lists come in an order that depends on the threads' timing, and the
    // footprint mass balance sums along them (deterministic results for any thread count)
    std::sort(covered_.begin(), covered_.end());
    std::sort(uncovered_.begin(), uncovered_.end(),
              [](const ClearedNode& a, const ClearedNode& b) { return a.node < b.node; });
    if (incremental) covered_excess_mass(L_, covered_, ns, covered_mass_);
    refill_uncovered(L_, flagged_, uncovered_);  // old sphere (owner) velocity at the node
    if (incremental) balance_footprint_mass(L_, uncovered_, covered_, covered_mass_);
    sync_owner_ghosts(L_);
    std::swap(flag_ref_, flag_target_);
    timings_.spheres_reflagged += (same_set && incremental) ? long(refl.size()) : long(ns);
  }
  flagged_ = spheres_;
  const double t1 = omp_get_wtime();
  if (incremental && link_mask_.size() == g_.N)
    update_link_masks(L_, uncovered_, covered_, link_mask_);
  else
    build_link_masks(L_, link_mask_);
  const double t2 = omp_get_wtime();
  timings_.flagging += t1 - t0;
  timings_.links += t2 - t1;
  geometry_dirty_ = false;
}

void Fluid::reset_flag_reference() {
  flag_ref_ = flagged_;
  flag_margin_.resize(flag_ref_.size());
  const long n = long(flag_ref_.size());
#pragma omp parallel for schedule(static) if (n >= 64)
  for (long s = 0; s < n; ++s) flag_margin_[s] = footprint_margin(g_, flag_ref_[s]);
}

// ---------------------------------------------------------------- stepping
void Fluid::step(int nsteps) {
  using namespace d3q19;
  const double abort_u2 = std::pow(p_.mach_abort * cs, 2);
  for (int it = 0; it < nsteps; ++it) {
    if (failed_step_ > 0)
      throw InstabilityError("lbm: this fluid aborted at time step " + std::to_string(failed_step_) +
                             " and cannot continue (its populations are those of the failed step); load a "
                             "checkpoint, call set_equilibrium, or build a new Fluid");
    if (geometry_dirty_) update_geometry();
    double t0 = omp_get_wtime();
    // periodic copies first (x, y, z in the swapped AA layout, z, y, x in the natural one:
    // boundary_periodic.hpp), then the walls
    const int np = n_periodic_;
    for (int a = 0; a < np; ++a) pre_faces_[L_.swapped ? a : np - 1 - a]->apply(L_);
    for (std::size_t a = np; a < pre_faces_.size(); ++a) pre_faces_[a]->apply(L_);
    double t1 = omp_get_wtime();
    // sphere links: the layers the kernel's sweep does not take now, the others in the sweep
    apply_sphere_links(L_, spheres_, link_mask_, p_.interpolated_bb, bfl_mass_, link_work_, link_rows_,
                       links_in_sweep_, links_per_node_);
    double t2 = omp_get_wtime();
    const double pass_s = link_rows_.seconds();
    for (auto& fb : post_faces_) fb->apply(L_);
    double t3 = omp_get_wtime();
    FusedLinks fl;
    fl.rows = &SphereLinkRows::rows_hook;
    fl.ctx = &link_rows_;
    fl.in_sweep = links_in_sweep_.data();
    fl.same_rows = links_per_node_;
    const KernelStats st = kernel_(L_, abort_u2, link_rows_.active ? &fl : nullptr, links_per_node_);
    L_.swapped = !L_.swapped;  // the kernel left the other AA layout
    double t4 = omp_get_wtime();
    double link_s = 0.0;  // mean time per thread in the links (separate pass and sweep)
    finish_sphere_links(link_rows_, p_.interpolated_bb, bfl_mass_, force_lat_, torque_lat_, &link_s);
    if (st.n_bad > 0) {
      // in place: the old state is gone. The step is not counted; the fluid refuses to go on.
      failed_step_ = step_ + 1;
      locate_and_throw(step_ + 1);
    }
    max_mach_ = std::sqrt(st.max_u2) / cs;
    max_mach_seen_ = std::max(max_mach_seen_, max_mach_);
    if (max_mach_ > p_.mach_warn && !warned_mach_) {
      warned_mach_ = true;
      warnings_.push_back("lbm: warning: Mach number " + fmt(max_mach_) + " > " + fmt(p_.mach_warn) +
                          " (max |u|/c_s over fluid nodes) at time step " + std::to_string(step_ + 1) +
                          " (t = " + fmt((step_ + 1) * p_.dt) + " s); results lose accuracy");
      if (!p_.quiet) std::cerr << warnings_.back() << "\n";
    }
    ++step_;
    publish_forces();
    double t5 = omp_get_wtime();
    timings_.faces += (t1 - t0) + (t3 - t2);
    // the links' time inside the kernel's sweep is counted as sphere_bc, not kernel
    const double in_sweep = link_s - pass_s;
    timings_.sphere_bc += (t2 - t1) + in_sweep;
    timings_.kernel += (t4 - t3) - in_sweep;
    timings_.guard += t5 - t4;
    timings_.steps += 1;
  }
}

void Fluid::publish_forces() {
  const std::size_t n3 = force_lat_.size();
  const bool avg = p_.average_forces && force_prev_lat_.size() == n3 && torque_prev_lat_.size() == n3;
  force_si_.resize(n3);
  torque_si_.resize(n3);
  for (std::size_t i = 0; i < n3; ++i) {
    const double F = avg ? 0.5 * (force_lat_[i] + force_prev_lat_[i]) : force_lat_[i];
    const double T = avg ? 0.5 * (torque_lat_[i] + torque_prev_lat_[i]) : torque_lat_[i];
    force_si_[i] = units_.force_to_si(F);
    torque_si_[i] = units_.torque_to_si(T);
  }
  force_prev_lat_ = force_lat_;
  torque_prev_lat_ = torque_lat_;
}

void Fluid::locate_and_throw(long step_number) const {
  using namespace d3q19;
  // scan the NEW state (in place, current layout) for the first fluid node with a non-finite
  // value or Mach > abort
  const double lim = p_.mach_abort;
  const Slots S = L_.slots();
  for (int k = 0; k < g_.nz; ++k)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const std::size_t n = g_.idx(i, j, k);
        if (!L_.fluid[n]) continue;
        double rho = 0, m[3] = {0, 0, 0};
        bool finite = true;
        for (int q = 0; q < Q; ++q) {
          const double v = pop_get(L_.fA.data(), long(n) + S.post[q], q);
          finite = finite && std::isfinite(v);
          rho += v;
          m[0] += cx[q] * v;
          m[1] += cy[q] * v;
          m[2] += cz[q] * v;
        }
        double u2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double u = (m[a] - 0.5 * rho * accel_lat_[a]) / rho;
          u2 += u * u;
        }
        const double ma = std::sqrt(u2) / cs;
        const std::string where = " at node (" + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) +
                                  ") at time step " + std::to_string(step_number) + " (t = " + fmt(step_number * p_.dt) +
                                  " s)";
        if (!finite || !std::isfinite(ma))
          throw InstabilityError("lbm: aborted: non-finite value" + where + "; step counter left at " +
                                 std::to_string(step_) + ", the fluid cannot continue");
        if (!(ma <= lim))
          throw InstabilityError("lbm: aborted: Mach number " + fmt(ma) + " > " + fmt(lim) + where +
                                 "; step counter left at " + std::to_string(step_) + ", the fluid cannot continue");
      }
  throw InstabilityError("lbm: aborted at time step " + std::to_string(step_number) + " (unlocated instability)");
}

// ---------------------------------------------------------------- fields
void Fluid::compute_macro(const Slots& S, std::size_t n, double& rho, double u[3]) const {
  using namespace d3q19;
  rho = 0;
  double m[3] = {0, 0, 0};
  for (int q = 0; q < Q; ++q) {
    const double v = pop_get(L_.fA.data(), long(n) + S.post[q], q);  // f*_q(n), current AA layout
    rho += v;
    m[0] += cx[q] * v;
    m[1] += cy[q] * v;
    m[2] += cz[q] * v;
  }
  for (int a = 0; a < 3; ++a) u[a] = (m[a] - 0.5 * rho * accel_lat_[a]) / rho;
}

namespace {
// Visit every interior node, in parallel over z: f(n, o) with n the lattice index (ghost
// layers included) and o = i + nx (j + ny k) the index in the output arrays.
template <class F>
void for_each_interior(const Geometry& g, F&& f) {
#pragma omp parallel for schedule(static) if (g.interior() >= 32768)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) f(g.idx(i, j, k), i + std::size_t(g.nx) * (j + std::size_t(g.ny) * k));
}
}  // namespace

std::vector<double> Fluid::pressure_field() const {
  const Slots S = L_.slots();
  std::vector<double> out(g_.interior(), 0.0);
  for_each_interior(g_, [&](std::size_t n, std::size_t o) {
    if (!L_.fluid[n]) return;
    double rho, u[3];
    compute_macro(S, n, rho, u);
    out[o] = units_.pressure_to_si(d3q19::cs2 * (rho - 1.0));
  });
  return out;
}

std::vector<double> Fluid::density_field() const {
  const Slots S = L_.slots();
  std::vector<double> out(g_.interior());
  for_each_interior(g_, [&](std::size_t n, std::size_t o) {
    double rho, u[3];
    if (links_per_node_ && !L_.fluid[n]) {  // solid nodes are not updated: their slots hold no state
      out[o] = units_.density_to_si(1.0);
      return;
    }
    compute_macro(S, n, rho, u);
    out[o] = units_.density_to_si(rho);
  });
  return out;
}

std::vector<double> Fluid::velocity_field() const {
  const Slots S = L_.slots();
  std::vector<double> out(3 * g_.interior(), 0.0);
  for_each_interior(g_, [&](std::size_t n, std::size_t o) {
    if (!L_.fluid[n]) return;
    double rho, u[3];
    compute_macro(S, n, rho, u);
    for (int a = 0; a < 3; ++a) out[3 * o + a] = units_.velocity_to_si(u[a]);
  });
  return out;
}

std::vector<std::uint8_t> Fluid::solid_field() const {
  std::vector<std::uint8_t> out(g_.interior());
  for_each_interior(g_, [&](std::size_t n, std::size_t o) { out[o] = L_.fluid[n] ? 0 : 1; });
  return out;
}

LayerProfiles Fluid::layer_profiles() const {
  const Slots S = L_.slots();
  LayerProfiles P;
  const int nz = g_.nz;
  P.z.resize(nz);
  P.pressure.resize(nz);
  P.ux.resize(nz);
  P.uy.resize(nz);
  P.uz.resize(nz);
  P.solid_fraction.resize(nz);
#pragma omp parallel for schedule(static) if (g_.interior() >= 32768)
  for (int k = 0; k < nz; ++k) {
    double sp = 0, su[3] = {0, 0, 0};
    long nf = 0, nsol = 0;
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const std::size_t n = g_.idx(i, j, k);
        if (!L_.fluid[n]) {
          ++nsol;
          continue;
        }
        double rho, u[3];
        compute_macro(S, n, rho, u);
        sp += d3q19::cs2 * (rho - 1.0);
        for (int a = 0; a < 3; ++a) su[a] += u[a];
        ++nf;
      }
    const double nan = std::nan("");
    P.z[k] = (k + 0.5) * p_.dx;
    P.pressure[k] = nf ? units_.pressure_to_si(sp / nf) : nan;
    P.ux[k] = nf ? units_.velocity_to_si(su[0] / nf) : nan;
    P.uy[k] = nf ? units_.velocity_to_si(su[1] / nf) : nan;
    P.uz[k] = nf ? units_.velocity_to_si(su[2] / nf) : nan;
    P.solid_fraction[k] = double(nsol) / (double(g_.nx) * g_.ny);
  }
  return P;
}

double Fluid::total_mass() const {
  const Slots S = L_.slots();
  double m = 0;
#pragma omp parallel for schedule(static) reduction(+ : m) if (g_.interior() >= 32768)
  for (int k = 0; k < g_.nz; ++k)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const std::size_t n = g_.idx(i, j, k);
        if (!L_.fluid[n]) continue;
        m += node_density(L_.fA.data(), S, n);
      }
  return units_.mass_to_si(m);
}

double Fluid::bfl_pending_mass() const {
  double m = 0;
  for (double v : bfl_mass_.debt) m += v;
  return units_.mass_to_si(m);
}

std::array<double, 3> Fluid::total_momentum() const {
  const Slots S = L_.slots();
  double px = 0, py = 0, pz = 0;
#pragma omp parallel for schedule(static) reduction(+ : px, py, pz) if (g_.interior() >= 32768)
  for (int k = 0; k < g_.nz; ++k)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const std::size_t n = g_.idx(i, j, k);
        if (!L_.fluid[n]) continue;
        double rho, u[3];
        compute_macro(S, n, rho, u);
        px += rho * u[0];
        py += rho * u[1];
        pz += rho * u[2];
      }
  return {units_.momentum_to_si(px), units_.momentum_to_si(py), units_.momentum_to_si(pz)};
}

void Fluid::set_equilibrium(const double* velocity, const double* pressure) {
  const Slots S = L_.slots();
  using namespace d3q19;
  const std::size_t NI = g_.interior();
  if (velocity)
    for (std::size_t o = 0; o < 3 * NI; ++o)
      if (!std::isfinite(velocity[o]))
        throw ParameterError("set_equilibrium: velocity[" + std::to_string(o) + "] is not finite");
  if (pressure)
    for (std::size_t o = 0; o < NI; ++o)
      if (!std::isfinite(pressure[o]))
        throw ParameterError("set_equilibrium: pressure[" + std::to_string(o) + "] is not finite");
#pragma omp parallel for schedule(static) if (g_.interior() >= 32768)
  for (int k = 0; k < g_.nz; ++k)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const std::size_t n = g_.idx(i, j, k), o = i + std::size_t(g_.nx) * (j + std::size_t(g_.ny) * k);
        double rho = 1.0, u[3] = {0, 0, 0};
        if (pressure) rho = 1.0 + units_.pressure_to_lat(pressure[o]) / cs2;
        if (velocity)
          for (int a = 0; a < 3; ++a) u[a] = units_.velocity_to_lat(velocity[3 * o + a]);
        // post-collision convention: sum_q f c_q = rho u + F/2
        for (int a = 0; a < 3; ++a) u[a] += 0.5 * accel_lat_[a];
        if (!L_.fluid[n]) {
          rho = 1.0;
          u[0] = u[1] = u[2] = 0.0;
        }
        for (int q = 0; q < Q; ++q) pop_set(L_.fA.data(), long(n) + S.post[q], q, feq(q, rho, u[0], u[1], u[2]));
      }
  failed_step_ = 0;  // a complete new state
  bfl_mass_ = BflMassBalance{};  // nothing pending in it
}

}  // namespace lbm
