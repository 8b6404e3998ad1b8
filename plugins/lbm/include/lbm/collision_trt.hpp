// Two-relaxation-time collision (Ginzburg) with Guo forcing split into even/odd parts.
// omega+ = 1/tau sets the viscosity; omega- from the magic parameter
//   Lambda = (1/omega+ - 1/2)(1/omega- - 1/2)   (3/16: wall location independent of viscosity).
#pragma once
#include "lbm/collision_pieces.hpp"
#include "lbm/d3q19.hpp"

namespace lbm {

struct CollisionTRT {
  double wp = 1.0, wm = 1.0;
  static CollisionTRT from_tau(double tau, double magic) {
    CollisionTRT c;
    c.wp = 1.0 / tau;
    c.wm = 1.0 / (magic / (tau - 0.5) + 0.5);
    return c;
  }
  // The collision in pieces (collision_pieces.hpp): rest() and pair<q>() for the pair q, q+1.
  // T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
  template <bool Forced, class T>
  LBM_INLINE void rest(T& f0, const CollisionPre<T>& m) const {
    using namespace d3q19;
    const double sp = 1.0 - 0.5 * wp;
    const T eq = w0 * m.rho * (1.0 - m.u2);
    T d = -wp * (f0 - eq);
    if (Forced) d += sp * w0 * (-3.0 * m.uF);
    f0 += d;
  }
  template <bool Forced, int q, class T>
  LBM_INLINE void pair(T& fq, T& fb, const CollisionPre<T>& m) const {
    using namespace d3q19;
    const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
    const T cu = cdot<q>(m.ux, m.uy, m.uz);
    const T fp = 0.5 * (fq + fb);
    const T fm = 0.5 * (fq - fb);
    const T eqp = w[q] * m.rho * (1.0 + 4.5 * cu * cu - m.u2);
    const T eqm = w[q] * m.rho * 3.0 * cu;
    T dp = -wp * (fp - eqp);
    T dm = -wm * (fm - eqm);
    if (Forced) {
      const T cF = cdot<q>(m.Fx, m.Fy, m.Fz);
      dp += sp * w[q] * (9.0 * cu * cF - 3.0 * m.uF);
      dm += sm * w[q] * 3.0 * cF;
    }
    fq += dp + dm;
    fb += dp - dm;
  }
  // f: pre-collision populations (in/out). F: force density (ignored unless Forced).
  template <bool Forced, class T>
  LBM_INLINE void collide(T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    collide_in_pieces<Forced>(*this, f, rho, ux, uy, uz, Fx, Fy, Fz);
  }
};

}  // namespace lbm
