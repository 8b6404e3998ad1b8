// Single-relaxation-time (BGK) collision with Guo forcing, omega = 1/tau.
#pragma once
#include "lbm/d3q19.hpp"

namespace lbm {

struct CollisionBGK {
  double om = 1.0;
  static CollisionBGK from_tau(double tau) {
    CollisionBGK c;
    c.om = 1.0 / tau;
    return c;
  }
  // T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
  template <bool Forced, class T>
  LBM_INLINE void collide(T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    using namespace d3q19;
    const T u2 = 1.5 * (ux * ux + uy * uy + uz * uz);
    const double s = 1.0 - 0.5 * om;
    const T uF = Forced ? T(ux * Fx + uy * Fy + uz * Fz) : splat<T>(0.0);
    static_for<Q>([&](auto Qc) {
      constexpr int q = decltype(Qc)::value;
      const T cu = cdot<q>(ux, uy, uz);
      const T eq = w[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - u2);
      T d = -om * (f[q] - eq);
      if (Forced) {
        const T cF = cdot<q>(Fx, Fy, Fz);
        d += s * w[q] * (3.0 * cF + 9.0 * cu * cF - 3.0 * uF);
      }
      f[q] += d;
    });
  }
};

}  // namespace lbm
