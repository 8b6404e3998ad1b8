// Applies all sphere links before the bulk kernel: writes the bounced (or interpolated)
// populations into the solid slots and accumulates the momentum exchanged per sphere.
// Links are visited node by node (z layers in static chunks, i fastest), the link fraction
// and the boundary point are computed from the current sphere position; the sums per sphere
// are per thread and reduced in thread order (deterministic for a given thread count).
#pragma once
#include <cstdint>
#include <vector>

#include "lbm/lattice.hpp"
#include "lbm/particles.hpp"
#include "lbm/sphere_links.hpp"

namespace lbm {

// Row-wise application of the sphere links (rows in parallel: the links of the fluid nodes of
// row (j,k) write only their own pull slots and read only fluid-node populations, which no
// link writes; both AA layouts): per-thread sums, reduced in thread order.
struct SphereLinkRows {
  struct Ctx {
    double* f = nullptr;
    const std::int32_t* own = nullptr;
    const std::uint32_t* mk = nullptr;
    const Sphere* sph = nullptr;
    const Geometry* g = nullptr;
    std::size_t N = 0;
    bool interpolated = false;
    Slots slots;  // AA layout of the populations at the time of setup
    bool per[3] = {false, false, false};
    double Ln[3] = {1, 1, 1}, iLn[3] = {1, 1, 1}, hL[3] = {0.5, 0.5, 0.5};
  } c;
  std::size_t ns = 0;
  int nt = 1;
  bool active = false;
  double* work = nullptr;  // nt x (6 ns + 8): Fx Fy Fz Tx Ty Tz per sphere, then padding

  void setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask, bool interpolated,
             std::vector<double>& work_, int nthreads);
  void row(int j, int k, int tid) const;  // all links of row (j, k)
  void finish(std::vector<double>& F, std::vector<double>& T, double* bc_seconds) const;
};

// F, T: 3 * n_spheres, lattice units, overwritten (force and torque on each sphere).
// work: scratch (per-thread sums), reused between calls.
void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, std::vector<double>& F, std::vector<double>& T, std::vector<double>& work);

}  // namespace lbm
