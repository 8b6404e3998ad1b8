// Constant-pressure open face with zero tangential velocity (fluid may enter or leave):
// Zou & He (1997) pressure condition in the D3Q19 form of Hecht & Harting (2010),
// applied at the last node layer next to the face (the pressure and u_t = 0 are imposed
// at the centres of that layer, i.e. half a spacing inside the face).
// For the node x of that layer, the post-streaming populations that arrive from inside
// (c_q . n >= 0 with n the outward normal) are known (pulled from fA); the unknown ones
// (c_q . n < 0) are
//   f_q = f_qbar + 6 w_q c_q.j + sum_t c_qt N_t,   N_t = j_t/3 - 1/2 sum_{c.n=0} f c_t,
// with rho = rho0 + p/cs^2, j_t = rho u_t - F_t/2 = -F_t/2 (u_t = 0, Guo shift) and the
// normal j_n from mass conservation. Known and unknown ones are read from / written into the
// pull slots of x (AA layouts: lattice.hpp).
#pragma once
#include <vector>

#include "lbm/boundary_face.hpp"

namespace lbm {

class PressureFace final : public FaceBoundary {
 public:
  // p_lat: excess pressure in lattice units; accel: body acceleration in lattice units
  PressureFace(int axis, int side, double p_lat, const double accel[3]) : axis_(axis), side_(side) {
    rho_w_ = 1.0 + p_lat / d3q19::cs2;
    for (int d = 0; d < 3; ++d) a_[d] = accel[d];
    for (int q = 0; q < d3q19::Q; ++q) {
      const int cn = d3q19::c(q, axis) * side;  // component along the outward normal
      if (cn < 0) in_.push_back(q);
      else if (cn == 0) tang_.push_back(q);
      else out_.push_back(q);
    }
  }
  void apply(Lattice& L) const override {
    using namespace d3q19;
    const Geometry& g = L.g;
    pop_t* f = L.fA.data();
    const Slots S = L.slots();
    const int a = axis_, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    const double rho = rho_w_;
    double j[3];
    j[t1] = -0.5 * rho * a_[t1];
    j[t2] = -0.5 * rho * a_[t2];
    for_face_layer(g, axis_, side_, [&](int i, int jj, int k) {
      const long x = long(g.idx(i, jj, k));
      double s0 = 0.0, sout = 0.0, m1 = 0.0, m2 = 0.0;
      double fk[Q];
      for (int q : tang_) {
        const double v = pop_get(f, x + S.pull[q], q);
        fk[q] = v;
        s0 += v;
        m1 += c(q, t1) * v;
        m2 += c(q, t2) * v;
      }
      for (int q : out_) {
        const double v = pop_get(f, x + S.pull[q], q);
        fk[q] = v;
        sout += v;
      }
      double jl[3];
      jl[t1] = j[t1];
      jl[t2] = j[t2];
      jl[a] = side_ * (s0 + 2.0 * sout - rho);
      const double N1 = jl[t1] / 3.0 - 0.5 * m1;
      const double N2 = jl[t2] / 3.0 - 0.5 * m2;
      for (int q : in_) {
        const double cj = cx[q] * jl[0] + cy[q] * jl[1] + cz[q] * jl[2];
        const double v = fk[opp[q]] + 6.0 * w[q] * cj + c(q, t1) * N1 + c(q, t2) * N2;
        pop_set(f, x + S.pull[q], q, v);
      }
    });
  }

 private:
  int axis_, side_;
  double rho_w_ = 1.0, a_[3] = {0, 0, 0};
  std::vector<int> in_, tang_, out_;
};

}  // namespace lbm
