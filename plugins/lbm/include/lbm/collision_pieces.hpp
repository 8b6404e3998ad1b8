// What the collision units share: the per-node terms computed once from the moments, and the
// whole collision of a node as its pieces (rest, then the pairs q, q+1 for q = 1, 3, .., 17).
// A collision unit provides rest<Forced>(f0, m) and pair<Forced, q>(fq, fb, m); the bulk
// kernel calls the pieces one pair at a time (loaded, relaxed and stored before the next pair
// is loaded: few live values), everything else collide(). Same arithmetic either way.
// T: double or a GCC vector of doubles (several nodes at once, same arithmetic per lane)
#pragma once
#include "lbm/d3q19.hpp"

namespace lbm {

template <class T>
struct CollisionPre {
  T rho, ux, uy, uz, Fx, Fy, Fz, u2, uF;  // u2 = 3/2 |u|^2, uF = u . F (0 unless forced)
};

template <bool Forced, class T>
LBM_INLINE CollisionPre<T> collision_prepare(T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) {
  const T u2 = 1.5 * (ux * ux + uy * uy + uz * uz);
  const T uF = Forced ? T(ux * Fx + uy * Fy + uz * Fz) : d3q19::splat<T>(0.0);
  return CollisionPre<T>{rho, ux, uy, uz, Fx, Fy, Fz, u2, uF};
}

// f: pre-collision populations (in/out). F: force density (ignored unless Forced).
template <bool Forced, class Coll, class T>
LBM_INLINE void collide_in_pieces(const Coll& c, T* f, T rho, T ux, T uy, T uz, T Fx, T Fy, T Fz) {
  const CollisionPre<T> m = collision_prepare<Forced>(rho, ux, uy, uz, Fx, Fy, Fz);
  c.template rest<Forced>(f[0], m);
  d3q19::static_for<9>([&](auto P) {
    constexpr int q = 2 * decltype(P)::value + 1;
    c.template pair<Forced, q>(f[q], f[q + 1], m);
  });
}

}  // namespace lbm
