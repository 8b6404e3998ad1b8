// Periodic pair of faces along one axis (AA layouts: lattice.hpp).
//  * swapped layout (before a streaming step): the streaming step pulls across the face from
//    the ghost plane, so each ghost plane receives the post-collision populations of the
//    opposite interior plane that point inwards (slot qbar, the layout's slot of f*_q).
//    Axes are processed in the order x, y, z over the full padded range of the other axes,
//    so edge and corner ghosts end up correct (as with the two-grid pull scheme).
//  * natural layout (after a streaming step): the streaming step pushed the populations that
//    leave the box into the ghost planes (slot q of the ghost node); each is moved into the
//    same slot of the opposite interior plane, where the next (local) step reads it. This is
//    the same copy run backwards: ghost -> interior, axes in the order z, y, x, over the full
//    padded range of the other axes (a corner population is moved twice).
#pragma once
#include <vector>

#include "lbm/boundary_face.hpp"

namespace lbm {

class PeriodicAxis final : public FaceBoundary {
 public:
  explicit PeriodicAxis(int axis) : axis_(axis) {
    for (int q = 0; q < d3q19::Q; ++q) {
      if (d3q19::c(q, axis) == +1) up_.push_back(q);
      if (d3q19::c(q, axis) == -1) down_.push_back(q);
    }
  }
  // The periodic axes must be applied in the order returned by this (x, y, z for the swapped
  // layout, z, y, x for the natural one); see Fluid::step.
  int axis() const { return axis_; }
  void apply(Lattice& L) const override {
    const Geometry& g = L.g;
    // tangential axes: t1 the one with the smaller stride (inner loop, contiguous for y/z faces)
    const int a = axis_, t1 = a == 0 ? 1 : 0, t2 = a == 2 ? 1 : 2;
    const int n = g.n(a), n1 = g.n(t1), n2 = g.n(t2);
    double* f = L.fA.data();
    const bool sw = L.swapped;
    const std::size_t N = g.N;
#pragma omp parallel for schedule(static) if (n1 * n2 >= 4096)
    for (int v2 = -1; v2 <= n2; ++v2) {
      for (int v1 = -1; v1 <= n1; ++v1) {
        int lo[3], lo_in[3], hi[3], hi_in[3];
        lo[t1] = lo_in[t1] = hi[t1] = hi_in[t1] = v1;
        lo[t2] = lo_in[t2] = hi[t2] = hi_in[t2] = v2;
        lo[a] = -1;  // ghost planes and the interior planes they mirror
        hi_in[a] = n - 1;
        hi[a] = n;
        lo_in[a] = 0;
        const std::size_t glo = g.idx(lo[0], lo[1], lo[2]), ihi = g.idx(hi_in[0], hi_in[1], hi_in[2]);
        const std::size_t ghi = g.idx(hi[0], hi[1], hi[2]), ilo = g.idx(lo_in[0], lo_in[1], lo_in[2]);
        if (sw) {
          // f*_q (q up) of the plane n-1 -> ghost plane -1, stored in slot qbar
          for (int q : up_) f[d3q19::opp[q] * N + glo] = f[d3q19::opp[q] * N + ihi];
          for (int q : down_) f[d3q19::opp[q] * N + ghi] = f[d3q19::opp[q] * N + ilo];
        } else {
          // f*_q (q up) pushed from the plane n-1 into the ghost plane n -> plane 0, slot q
          for (int q : up_) f[q * N + ilo] = f[q * N + ghi];
          for (int q : down_) f[q * N + ihi] = f[q * N + glo];
        }
      }
    }
  }

 private:
  int axis_;
  std::vector<int> up_, down_;
};

}  // namespace lbm
