// Parameters of a fluid run (all SI).
#pragma once
#include <array>
#include <string>

namespace lbm {

enum class FaceType { Periodic = 0, NoSlip = 1, MovingWall = 2, Pressure = 3 };
enum class Collision { TRT = 0, BGK = 1 };
enum class Refill { Equilibrium = 0 };  // equilibrium at the local mean density and the wall velocity

// Boundary condition of one face of the box. Faces are numbered
// 0: x-, 1: x+, 2: y-, 3: y+, 4: z-, 5: z+.
struct Face {
  FaceType type = FaceType::Periodic;
  std::array<double, 3> velocity{{0.0, 0.0, 0.0}};  // MovingWall: wall velocity [m/s] (tangential part used)
  double pressure = 0.0;                             // Pressure: excess pressure p - p0 [Pa]
  static Face periodic() { return Face{}; }
  static Face no_slip() { Face f; f.type = FaceType::NoSlip; return f; }
  static Face moving_wall(double ux, double uy, double uz) {
    Face f; f.type = FaceType::MovingWall; f.velocity = {{ux, uy, uz}}; return f;
  }
  static Face pressure_outlet(double p_excess) { Face f; f.type = FaceType::Pressure; f.pressure = p_excess; return f; }
};

const char* face_name(int face);  // "x-", "x+", ...
const char* face_type_name(FaceType t);

struct FluidParams {
  // Lattice size: either nx, ny, nz (nodes) or the physical lengths Lx, Ly, Lz [m]
  // (then n = L/dx must be a whole number within 1e-9 relative). If both are given they must agree.
  int nx = 0, ny = 0, nz = 0;
  double Lx = 0.0, Ly = 0.0, Lz = 0.0;
  double dx = 0.0;   // lattice spacing [m]
  double dt = 0.0;   // LBM time step [s]
  double rho = 0.0;  // fluid density [kg/m^3]
  double eta = 0.0;  // DYNAMIC viscosity [Pa s]; tau = 3 eta dt / (rho dx^2) + 1/2
  std::array<Face, 6> faces{};  // default: all periodic
  Collision collision = Collision::TRT;
  double magic = 3.0 / 16.0;  // TRT magic parameter Lambda
  // Body force on the fluid as an ACCELERATION [m/s^2] (force per unit mass);
  // the force density is rho_local * body_accel.
  std::array<double, 3> body_accel{{0.0, 0.0, 0.0}};
  bool interpolated_bb = false;  // linear interpolated bounce-back (BFL 2001) on sphere links
  // Per-node sphere links (half-way bounce-back only): the links of each row block are applied
  // inside the bulk kernel's sweep just before the kernel updates those rows, and solid nodes are
  // not updated (stream_collide.hpp). Same populations as the separate pass, forces to
  // round-off. The environment variable LBM_PER_NODE_LINKS=1 / 0 (read at construction)
  // overrides this field. Ignored with interpolated_bb (BFL keeps the separate pass).
  bool links_per_node = false;
  // Hydrodynamic radius: the fluid sees every sphere with radius r + radius_shift dx (in
  // lattice spacings, |shift| <= 0.5). A calibration of the sub-grid wall position: at
  // d/dx = 10 the permeability of dense packings is 6-14 % too high with either scheme and a
  // shift of ~0.03 dx removes it (cases/permeability, records/paper/checks/permeability).
  double radius_shift = 0.0;
  // forces()/torques() are the mean of the momentum exchange of the last two time steps
  // (Ladd 1994). The D3Q19 staggered momentum invariant sum_x (-1)^(x_a + t) j_a oscillates
  // with period 2 and is not damped by collision or bounce-back; in fluid nodes nearly closed
  // in by grains in near contact it holds undamped alternating momentum whose force, fed back
  // through the grain velocity, pumps it (measured: Mach 0.3 within 0.05 s in a smoke bed at
  // rest). The two-step mean cancels the alternating part. false: last step only.
  bool average_forces = true;
  Refill refill = Refill::Equilibrium;
  double u_max_expected = 0.0;  // [m/s], only for the startup log (expected max Mach)
  double mach_warn = 0.1;       // warn when max |u|/c_s over fluid nodes exceeds this
  double mach_abort = 0.3;      // abort (InstabilityError) above this
  bool quiet = false;           // do not print warnings to stderr (they are still kept in warnings())
};

}  // namespace lbm
