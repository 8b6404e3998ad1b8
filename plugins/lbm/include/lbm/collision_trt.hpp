// Two-relaxation-time collision (Ginzburg) with Guo forcing split into even/odd parts.
// omega+ = 1/tau sets the viscosity; omega- from the magic parameter
//   Lambda = (1/omega+ - 1/2)(1/omega- - 1/2)   (3/16: wall location independent of viscosity).
#pragma once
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
  // f: pre-collision populations (in/out). F: force density (ignored unless Forced).
  // T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
  template <bool Forced, class T>
  LBM_INLINE void collide(T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    using namespace d3q19;
    const T u2 = 1.5 * (ux * ux + uy * uy + uz * uz);
    const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
    const T uF = Forced ? T(ux * Fx + uy * Fy + uz * Fz) : splat<T>(0.0);
    {
      const T eq = w0 * rho * (1.0 - u2);
      T d = -wp * (f[0] - eq);
      if (Forced) d += sp * w0 * (-3.0 * uF);
      f[0] += d;
    }
    static_for<9>([&](auto P) {
      constexpr int q = 2 * decltype(P)::value + 1;
      constexpr int b = q + 1;
      const T cu = cdot<q>(ux, uy, uz);
      const T fp = 0.5 * (f[q] + f[b]);
      const T fm = 0.5 * (f[q] - f[b]);
      const T eqp = w[q] * rho * (1.0 + 4.5 * cu * cu - u2);
      const T eqm = w[q] * rho * 3.0 * cu;
      T dp = -wp * (fp - eqp);
      T dm = -wm * (fm - eqm);
      if (Forced) {
        const T cF = cdot<q>(Fx, Fy, Fz);
        dp += sp * w[q] * (9.0 * cu * cF - 3.0 * uF);
        dm += sm * w[q] * 3.0 * cF;
      }
      f[q] += dp + dm;
      f[b] += dp - dm;
    });
  }
};

}  // namespace lbm
