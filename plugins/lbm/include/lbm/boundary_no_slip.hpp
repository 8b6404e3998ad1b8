// No-slip wall on a box face, half-way bounce-back: the wall lies on the face of the box,
// half a spacing beyond the last node layer. f_q(x, t+1) = f*_qbar(x, t), i.e.
// pull(x, q) <- post(x, qbar) (AA layouts: lattice.hpp).
#pragma once
#include <vector>

#include "lbm/boundary_face.hpp"

namespace lbm {

class NoSlipFace final : public FaceBoundary {
 public:
  NoSlipFace(int axis, int side) : axis_(axis), side_(side) {
    for (int q = 0; q < d3q19::Q; ++q)
      if (d3q19::c(q, axis) == -side) in_.push_back(q);
  }
  void apply(Lattice& L) const override {
    const Geometry& g = L.g;
    pop_t* f = L.fA.data();
    const Slots S = L.slots();
    for_face_layer(g, axis_, side_, [&](int i, int j, int k) {
      const long x = long(g.idx(i, j, k));
      for (int q : in_) f[x + S.pull[q]] = f[x + S.post[d3q19::opp[q]]];
    });
  }

 private:
  int axis_, side_;
  std::vector<int> in_;
};

}  // namespace lbm
