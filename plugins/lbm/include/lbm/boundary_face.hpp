// Interface of a box-face boundary operator. Every operator is selected once at setup
// and applied once per step (before the bulk kernel): it writes, into the ghost slots
// x - c_q of the fluid nodes x next to its face, the population f_q that x pulls.
#pragma once
#include "lbm/lattice.hpp"

namespace lbm {

class FaceBoundary {
 public:
  virtual ~FaceBoundary() = default;
  virtual void apply(Lattice& L) const = 0;
};

// Calls fn(i, j, k) for every interior node of the layer next to face (axis, side), side = -1 or +1.
template <class Fn>
inline void for_face_layer(const Geometry& g, int axis, int side, Fn&& fn) {
  const int t1 = axis == 0 ? 1 : 0, t2 = axis == 2 ? 1 : 2;  // t1: smaller stride (inner loop)
  const int n1 = g.n(t1), n2 = g.n(t2);
  const int b = side < 0 ? 0 : g.n(axis) - 1;
#pragma omp parallel for schedule(static) if (n1 * n2 >= 4096)
  for (int v2 = 0; v2 < n2; ++v2) {
    for (int v1 = 0; v1 < n1; ++v1) {
      int c[3];
      c[axis] = b;
      c[t1] = v1;
      c[t2] = v2;
      fn(c[0], c[1], c[2]);
    }
  }
}

}  // namespace lbm
