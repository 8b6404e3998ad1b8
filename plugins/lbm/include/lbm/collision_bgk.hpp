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
  // The collision of one node in pieces, as CollisionTRT's (prepare, rest, pair<q> for
  // q = 1, 3, .., 17; collide() is all of them). BGK relaxes each population on its own.
  // T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
  template <class T>
  struct Pre {
    T rho, ux, uy, uz, Fx, Fy, Fz, u2, uF;
  };
  template <bool Forced, class T>
  LBM_INLINE Pre<T> prepare(T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    const T u2 = 1.5 * (ux * ux + uy * uy + uz * uz);
    const T uF = Forced ? T(ux * Fx + uy * Fy + uz * Fz) : d3q19::splat<T>(0.0);
    return Pre<T>{rho, ux, uy, uz, Fx, Fy, Fz, u2, uF};
  }
  template <bool Forced, int q, class T>
  LBM_INLINE void one(T& f, const Pre<T>& m) const {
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
  LBM_INLINE void rest(T& f0, const Pre<T>& m) const {
    one<Forced, 0>(f0, m);
  }
  template <bool Forced, int q, class T>
  LBM_INLINE void pair(T& fq, T& fb, const Pre<T>& m) const {
    one<Forced, q>(fq, m);
    one<Forced, q + 1>(fb, m);
  }
  // f: pre-collision populations (in/out). F: force density (ignored unless Forced).
  template <bool Forced, class T>
  LBM_INLINE void collide(T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) const {
    const Pre<T> m = prepare<Forced>(rho, ux, uy, uz, Fx, Fy, Fz);
    rest<Forced>(f[0], m);
    d3q19::static_for<9>([&](auto P) {
      constexpr int q = 2 * decltype(P)::value + 1;
      pair<Forced, q>(f[q], f[q + 1], m);
    });
  }
};

}  // namespace lbm
