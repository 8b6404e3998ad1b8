// Moving wall on a box face (half-way bounce-back with the moving-wall term, Ladd 1994):
//   f_q(x, t+1) = f*_qbar(x, t) + 6 w_q rho0 (c_q . u_w),  rho0 = 1 (lattice reference density).
// Only the tangential part of u_w is used (the wall does not move through the box).
#pragma once
#include <vector>

#include "lbm/boundary_face.hpp"

namespace lbm {

class MovingWallFace final : public FaceBoundary {
 public:
  // uw: wall velocity in lattice units
  MovingWallFace(int axis, int side, const double uw[3]) : axis_(axis), side_(side) {
    double u[3] = {uw[0], uw[1], uw[2]};
    u[axis] = 0.0;
    for (int q = 0; q < d3q19::Q; ++q)
      if (d3q19::c(q, axis) == -side) {
        in_.push_back(q);
        term_.push_back(6.0 * d3q19::w[q] * (d3q19::cx[q] * u[0] + d3q19::cy[q] * u[1] + d3q19::cz[q] * u[2]));
      }
  }
  void apply(Lattice& L) const override {
    const Geometry& g = L.g;
    pop_t* f = L.fA.data();
    const Slots S = L.slots();
    const int nq = int(in_.size());
    for_face_layer(g, axis_, side_, [&](int i, int j, int k) {
      const long x = long(g.idx(i, j, k));
      for (int m = 0; m < nq; ++m) {
        const int q = in_[m];
        f[x + S.pull[q]] = f[x + S.post[d3q19::opp[q]]] + term_[m];
      }
    });
  }

 private:
  int axis_, side_;
  std::vector<int> in_;
  std::vector<double> term_;
};

}  // namespace lbm
