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
    pop_t* f = L.fA.data();
    const bool sw = L.swapped;
    const std::size_t N = g.N;
    const long s1 = g.stride(t1);
    const long span = long(g.stride(a)) * (n + 1);  // ghost plane -1 -> interior plane n-1 (or n -> 0)
    // One direction at a time, rows in order: every copy is a constant-stride stream in one
    // array (the hardware prefetcher follows it; per row all 10 arrays were a scattered miss
    // each). The copies of one axis are independent (distinct slots), so the order is free.
#pragma omp parallel if (n1 * n2 >= 4096)
    for (int u = 0; u < int(up_.size() + down_.size()); ++u) {
      const bool up = u < int(up_.size());
      const int q = up ? up_[u] : down_[u - up_.size()];
      // (src, dst) offsets relative to the low ghost node glo of a line along the axis
      long src, dst;
      if (sw) {
        // f*_q (q up) of plane n-1 -> ghost plane -1 (slot qbar); q down: plane 0 -> ghost n
        const long sl = long(d3q19::opp[q]) * long(N);
        src = sl + (up ? span - long(g.stride(a)) : long(g.stride(a)));
        dst = sl + (up ? 0 : span);
      } else {
        // f*_q pushed into ghost plane n (q up) -> plane 0, slot q; q down: ghost -1 -> plane n-1
        const long sl = long(q) * long(N);
        src = sl + (up ? span : 0);
        dst = sl + (up ? long(g.stride(a)) : span - long(g.stride(a)));
      }
#pragma omp for schedule(static) nowait
      for (int v2 = -1; v2 <= n2; ++v2) {
        int lo[3];
        lo[a] = -1;
        lo[t1] = -1;
        lo[t2] = v2;
        pop_t* row = f + g.idx(lo[0], lo[1], lo[2]);
        for (int v1 = 0; v1 <= n1 + 1; ++v1) row[dst + v1 * s1] = row[src + v1 * s1];
      }
    }
  }

 private:
  int axis_;
  std::vector<int> up_, down_;
};

}  // namespace lbm
