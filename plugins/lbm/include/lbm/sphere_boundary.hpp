// The sphere links: writes the bounced (or interpolated) populations into the pull slots of the
// fluid nodes next to sphere nodes and accumulates the momentum exchanged per sphere.
// The links of a layer are evaluated for a block of rows at a time (rows_fn below), either in
// a separate pass over whole layers before the pressure faces, or inside the bulk kernel's
// sweep (stream_collide.hpp, FusedLinks): there the links of rows j .. j + B - 1 of layer
// k + 1 are evaluated just before the kernel updates rows j - B .. j - 1 of layer k, while the
// populations they read are in the cache the kernel is about to use. The AA in-place update
// allows exactly this lag: a link of node x reads f*_q(x), f*_qbar(x) and f*_q(x - c_q), slots
// that the kernel's update of x + c_q, x - c_q and x rewrites, and writes the slot x pulls
// (lattice.hpp); so the links of row (j, k) must come before the kernel of rows j-1 .. j+1 of
// layers k-1 .. k+1, and a row block one block and one layer ahead of the kernel is the
// earliest place that is late enough for nothing and early enough for all of them. The layers
// at the ends of the kernel's thread chunks (whose neighbours another thread updates) take
// the separate pass, before the kernel.
// Within a row block the links are taken direction by direction and in node order (i fastest)
// within a direction; the link fraction and the boundary point are computed from the current
// sphere position; the sums per sphere are per thread and reduced in thread order
// (deterministic for a given thread count: the layers go to the threads by a static schedule).
#pragma once
#include <cstdint>
#include <vector>

#include "lbm/bfl_mass_balance.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/lattice.hpp"
#include "lbm/particles.hpp"
#include "lbm/sphere_links.hpp"

namespace lbm {

// Row-block application of the sphere links (blocks in parallel: the links of the fluid nodes
// of a row write only their own pull slots and read only fluid-node populations, which no
// link writes; both AA layouts): per-thread sums, reduced in thread order.
struct SphereLinkRows {
  struct Tab {  // per direction q: offsets of the node / slots, c_q, |c_q|^2, weights
    long off[d3q19::Q], post[d3q19::Q], postb[d3q19::Q], pullb[d3q19::Q];
    double cx[d3q19::Q], cy[d3q19::Q], cz[d3q19::Q], cc[d3q19::Q], icc[d3q19::Q], w6[d3q19::Q], w2[d3q19::Q];
  };
  struct SoA {  // the spheres, lattice units, one array per component (in the work buffer)
    const double *x = nullptr, *y = nullptr, *z = nullptr, *r2 = nullptr;
    const double *vx = nullptr, *vy = nullptr, *vz = nullptr, *wx = nullptr, *wy = nullptr, *wz = nullptr;
    const double* shift = nullptr;  // BFL only: per sphere, subtracted from every incoming population
  };
  struct Ctx {
    pop_t* f = nullptr;
    const std::int32_t* own = nullptr;
    const std::uint32_t* mk = nullptr;
    const Geometry* g = nullptr;
    bool interpolated = false;
    bool per[3] = {false, false, false};
    double Ln[3] = {1, 1, 1}, hL[3] = {0.5, 0.5, 0.5};
    Tab tab;
    SoA soa;
  } c;
  void (*rows_fn)(const Ctx&, int, int, int, double*) = nullptr;  // per instruction set (kernel_isa)
  std::size_t ns = 0;
  int nt = 1;
  bool active = false;
  static constexpr int kAcc = 8;  // per sphere and thread: Fx Fy Fz Tx Ty Tz, BFL excess, link count
  double* work = nullptr;  // nt x (kAcc ns + 8): the sums per sphere, the thread's seconds, padding; then the SoA

  // per_node (half-way only): the rows are evaluated node by node (per_node_links.hpp)
  void setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask, bool interpolated,
             const double* bfl_shift, std::vector<double>& work_, int nthreads, bool per_node = false);
  void rows(int k, int j0, int j1, int tid) const;  // the links of rows j0 .. j1 - 1 of z layer k
  double seconds() const;  // mean time per thread spent in rows() since setup
  static void rows_hook(const void* self, int k, int j0, int j1, int tid);  // the same, for FusedLinks
  // F, T (3 per sphere) and the BFL outputs from the per-thread sums; bc_seconds: the mean
  // time per thread spent in rows()
  void finish(std::vector<double>& F, std::vector<double>& T, BflMassBalance* bfl, double* bc_seconds) const;
};

// Sets up R for this step (BFL: the mass shift of each sphere, bfl_mass_balance.hpp) and applies
// the links of every layer k with !in_sweep[k] (all layers if in_sweep is empty); the others are
// left to the kernel's sweep (R.rows_hook). work: scratch (per-thread sums), reused. per_node:
// the per-node half-way links (per_node_links.hpp; not with interpolated).
void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, BflMassBalance& bfl, std::vector<double>& work, SphereLinkRows& R,
                        const std::vector<std::uint8_t>& in_sweep, bool per_node = false);
// After the kernel: F, T (3 * n_spheres, lattice units, overwritten: force and torque on each
// sphere), the BFL balance updated; link_seconds: mean time per thread in the links (or null).
void finish_sphere_links(const SphereLinkRows& R, bool interpolated, BflMassBalance& bfl, std::vector<double>& F,
                         std::vector<double>& T, double* link_seconds);

}  // namespace lbm
