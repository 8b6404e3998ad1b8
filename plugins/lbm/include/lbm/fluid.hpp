// lbm::Fluid — the facade used by the DEM adapters (YADE engine, LIGGGHTS fix) and Python.
// Everything in and out is SI:
//   lengths [m], velocities [m/s], angular velocities [rad/s], forces [N], torques [N m],
//   pressures [Pa] (EXCESS pressure p - p0, p0 = rho c_s^2), density [kg/m^3],
//   viscosity: DYNAMIC eta [Pa s]; body force: ACCELERATION [m/s^2].
// Frame: origin at the box corner, x in [0, nx dx), node (i,j,k) centred at ((i+1/2) dx, ...).
// Arrays are flattened with i fastest: index i + nx*(j + ny*k) (times 3 + component for vectors).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lbm/boundary_face.hpp"
#include "lbm/fields.hpp"
#include "lbm/lattice.hpp"
#include "lbm/params.hpp"
#include "lbm/particle_flagging.hpp"
#include "lbm/particles.hpp"
#include "lbm/sphere_boundary.hpp"
#include "lbm/sphere_links.hpp"
#include "lbm/stream_collide.hpp"
#include "lbm/units.hpp"

namespace lbm {

struct StepTimings {  // accumulated wall time [s] per phase since construction (or reset)
  double flagging = 0, links = 0, faces = 0, sphere_bc = 0, kernel = 0, guard = 0;
  long steps = 0;
  long spheres_reflagged = 0;  // spheres whose footprint was recomputed (moved beyond their margin)
};

class Fluid {
 public:
  explicit Fluid(const FluidParams& p);  // throws ParameterError (tau, lengths, faces, ...)

  // ---- description
  int nx() const { return g_.nx; }
  int ny() const { return g_.ny; }
  int nz() const { return g_.nz; }
  double dx() const { return units_.dx(); }
  double dt() const { return units_.dt(); }
  double tau() const { return tau_; }
  double omega_minus() const { return omega_minus_; }
  const Units& units() const { return units_; }
  const FluidParams& params() const { return p_; }
  std::string startup_log() const;  // tau, lattice size, d/dx, expected max Mach ...

  // ---- spheres (SI). vx..wz and fixed may be null (zero / not fixed).
  // Positions may be unwrapped along periodic axes. Call before step() whenever they move.
  void set_spheres(std::size_t n, const double* x, const double* y, const double* z, const double* r,
                   const double* vx = nullptr, const double* vy = nullptr, const double* vz = nullptr,
                   const double* wx = nullptr, const double* wy = nullptr, const double* wz = nullptr,
                   const std::uint8_t* fixed = nullptr);
  std::size_t n_spheres() const { return spheres_.size(); }
  std::size_t n_links() const;

  // ---- time stepping
  // throws InstabilityError (Mach > mach_abort, non-finite): the step counter is left as it
  // was, but the populations (updated in place) are those of the failed step, so the fluid
  // refuses further steps until load() or set_equilibrium().
  void step(int nsteps = 1);
  bool failed() const { return failed_step_ > 0; }
  // AA layout of the populations: true = the next step is a streaming step (even step count
  // from a fresh start). Diagnostics and tests.
  bool aa_swapped() const { return L_.swapped; }
  // true: the sphere links are per node (FluidParams::links_per_node or LBM_PER_NODE_LINKS=1, and
  // half-way bounce-back); false: the separate pass (or LBM_FUSED_LINKS)
  bool links_per_node() const { return links_per_node_; }
  long time_step_count() const { return step_; }
  double time() const { return units_.time_to_si(double(step_)); }
  // Hydrodynamic force [N] / torque about the centre [N m] on each sphere, flattened (3 per
  // sphere): mean of the last two steps (params.average_forces, default) or the last step.
  const std::vector<double>& forces() const { return force_si_; }
  const std::vector<double>& torques() const { return torque_si_; }
  double max_mach() const { return max_mach_; }  // max |u|/c_s over fluid nodes, last step
  double max_mach_seen() const { return max_mach_seen_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // ---- fields (SI, i fastest)
  std::vector<double> pressure_field() const;  // excess pressure [Pa], 0 at solid nodes
  std::vector<double> density_field() const;   // [kg/m^3], rho at solid nodes
  std::vector<double> velocity_field() const;  // [m/s], 3 per node, 0 at solid nodes
  std::vector<std::uint8_t> solid_field() const;  // 1 = inside a sphere
  LayerProfiles layer_profiles() const;
  double total_mass() const;                   // [kg] over fluid nodes
  // [kg] BFL excess mass the sphere links put in and have not yet taken out (bfl_mass_balance.hpp):
  // total_mass() - bfl_pending_mass() is what the links conserve; 0 with half-way bounce-back
  double bfl_pending_mass() const;
  std::array<double, 3> total_momentum() const;  // [kg m/s] over fluid nodes, sum rho u dx^3

  // ---- state
  // Set the fluid to equilibrium with the given velocity [m/s] (3 per node) and excess
  // pressure [Pa] (1 per node); null = zero.
  void set_equilibrium(const double* velocity, const double* pressure);
  void set_body_accel(double ax, double ay, double az);
  void save(const std::string& path) const;  // throws CheckpointError; atomic (tmp + rename)
  void load(const std::string& path);        // throws CheckpointError; state unchanged on error

  const StepTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = StepTimings{}; }

 private:
  void validate_and_setup();
  void build_faces();
  void build_kernel();
  void update_geometry();
  void locate_and_throw(long step_number) const;
  void compute_macro(const Slots& S, std::size_t n, double& rho, double u[3]) const;

  FluidParams p_;
  Units units_;
  Geometry g_;
  Lattice L_;
  double tau_ = 1.0, omega_minus_ = 1.0;
  double accel_lat_[3] = {0, 0, 0};
  std::vector<std::unique_ptr<FaceBoundary>> pre_faces_, post_faces_;  // before / after sphere links
  int n_periodic_ = 0;  // pre_faces_[0 .. n_periodic_) are the periodic axes, in x, y, z order
  // bulk kernel (in place, AA pattern; the caller flips L_.swapped)
  std::function<KernelStats(Lattice&, double, const FusedLinks*, bool)> kernel_;
  std::vector<std::uint8_t> links_in_sweep_;  // per layer: its sphere links are evaluated in the kernel's sweep
  bool links_per_node_ = false;  // per-node links: in the sweep on the rows being updated, solid nodes not updated
  bool per_node_requested_ = false;  // links_per_node or LBM_PER_NODE_LINKS=1 (not used with BFL)
  SphereLinkRows link_rows_;                  // the sphere links of the current step

  SphereSet spheres_, flagged_;  // current spheres; the spheres of the last geometry update (refill)
  // the spheres whose footprints the owner field holds (each within its footprint margin of
  // flagged_: same footprint), the margins, scratch (particle_flagging.hpp: footprint_margin)
  SphereSet flag_ref_, flag_target_;
  std::vector<double> flag_margin_;
  std::vector<int> flag_moved_;
  void reset_flag_reference();  // flag_ref_ = flagged_, margins (after a checkpoint load)
  bool geometry_dirty_ = false;
  std::vector<std::uint32_t> link_mask_;  // per padded node: bit q = link x -> x + c_q into a sphere
  std::vector<ClearedNode> uncovered_;     // scratch of update_geometry
  std::vector<std::size_t> covered_;
  std::vector<double> covered_mass_;       // scratch: excess fluid mass covered per sphere this flagging
  FlagScratch flag_work_;
  std::vector<double> link_work_;          // per-thread force/torque sums of the sphere links
  BflMassBalance bfl_mass_;                // BFL links' mass balance per sphere (checkpointed)
  std::vector<double> force_lat_, torque_lat_, force_si_, torque_si_;
  std::vector<double> force_prev_lat_, torque_prev_lat_;  // last step's (for average_forces)
  void publish_forces();  // force_si_/torque_si_ from the lattice sums (+ previous step)

  long step_ = 0;
  long failed_step_ = 0;  // > 0: a step aborted (in place: the state is that of the failed step)
  double max_mach_ = 0, max_mach_seen_ = 0;
  bool warned_mach_ = false;
  std::vector<std::string> warnings_;
  StepTimings timings_;
};

}  // namespace lbm
