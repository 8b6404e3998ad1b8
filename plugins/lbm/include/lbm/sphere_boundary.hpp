// Applies all sphere links before the bulk kernel: writes the bounced (or interpolated)
// populations into the solid slots and accumulates the momentum exchanged per sphere.
// Links are visited z layer by z layer (layers in static chunks of two over the threads), in a
// layer direction by direction and in node order (i fastest) within a direction; the link fraction
// and the boundary point are computed from the current sphere position; the sums per sphere
// are per thread and reduced in thread order (deterministic for a given thread count).
#pragma once
#include <cstdint>
#include <vector>

#include "lbm/bfl_mass_balance.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/lattice.hpp"
#include "lbm/particles.hpp"
#include "lbm/sphere_links.hpp"

namespace lbm {

// Layer-wise application of the sphere links (layers in parallel: the links of the fluid nodes
// of layer k write only their own pull slots and read only fluid-node populations, which no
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
  void (*layer_fn)(const Ctx&, int, double*) = nullptr;  // per instruction set (kernel_isa)
  std::size_t ns = 0;
  int nt = 1;
  bool active = false;
  static constexpr int kAcc = 8;  // per sphere and thread: Fx Fy Fz Tx Ty Tz, BFL excess, link count
  double* work = nullptr;  // nt x (kAcc ns + 8): the sums per sphere, then padding; then the SoA

  void setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask, bool interpolated,
             const double* bfl_shift, std::vector<double>& work_, int nthreads);
  void layer(int k, int tid) const;  // all links of z layer k
  void finish(std::vector<double>& F, std::vector<double>& T, BflMassBalance* bfl, double* bc_seconds) const;
};

// F, T: 3 * n_spheres, lattice units, overwritten (force and torque on each sphere).
// work: scratch (per-thread sums), reused between calls. bfl: the BFL mass balance (used and
// updated only when interpolated; bfl_mass_balance.hpp).
void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, BflMassBalance& bfl, std::vector<double>& F, std::vector<double>& T,
                        std::vector<double>& work);

}  // namespace lbm
