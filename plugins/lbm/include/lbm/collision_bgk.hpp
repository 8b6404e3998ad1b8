// Single-relaxation-time (BGK) collision with Guo forcing, omega = 1/tau.
#pragma once
#include "lbm/collision_pieces.hpp"
#include "lbm/d3q19.hpp"

namespace lbm {

struct CollisionBGK {
  double om = 1.0;
  static CollisionBGK from_tau(double tau) {
    CollisionBGK c;
    c.om = 1.0 / tau;
    return c;
  }
  // The collision in pieces (collision_pieces.hpp); BGK relaxes each population on its own.
  // T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
  template <bool Forced, int q, class T>
  LBM_INLINE void one(T& f, const CollisionPre<T>& m) const {
    using namespace d3q19;
    const double s = 1.0 - 0.5 * om;
    const T cu = cdot<q>(m.ux, m.uy, m.uz);
    const T eq = w[q] * m.rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - m.u2);
    T d = -om * (f - eq);
    if (Forced) {
      const T cF = cdot<q>(m.Fx, m.Fy, m.Fz);
      d += s * w[q] * (3.0 * cF + 9.0 * cu * cF - 3.0 * m.uF);
    }
    f += d;
  }
  template <bool Forced, class T>
  LBM_INLINE void rest(T& f0, const CollisionPre<T>& m) const {
    one<Forced, 0>(f0, m);
  }
  template <bool Forced, int q, class T>
  LBM_INLINE void pair(T& fq, T& fb, const CollisionPre<T>& m) const {
    one<Forced, q>(fq, m);
    one<Forced, q + 1>(fb, m);
  }
  // f: pre-collision populations (in/out). F: force density (ignored unless Forced).
  template <bool Forced, class T>
  LBM_INLINE void collide(T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    collide_in_pieces<Forced>(*this, f, rho, ux, uy, uz, Fx, Fy, Fz);
  }
};

}  // namespace lbm
