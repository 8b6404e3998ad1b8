// D3Q19 stencil: velocities, weights, opposite directions.
// Ordering: 0 rest; 1..6 faces; 7..18 edges; opposite pairs are (1,2),(3,4),...,(17,18).
#pragma once
#include <type_traits>
#include <utility>

// always inlined: the kernel's inner loop vectorises only if the whole collision is inlined
// (an out-of-line call per node made the bulk kernel run scalar)
#define LBM_INLINE inline __attribute__((always_inline))

namespace lbm {
namespace d3q19 {

constexpr int Q = 19;
constexpr int cx[Q] = {0, 1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0};
constexpr int cy[Q] = {0, 0, 0, 1, -1, 0, 0, 1, -1, -1, 1, 0, 0, 0, 0, 1, -1, 1, -1};
constexpr int cz[Q] = {0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 1, -1, -1, 1, 1, -1, -1, 1};
constexpr double w0 = 1.0 / 3.0, w1 = 1.0 / 18.0, w2 = 1.0 / 36.0;
constexpr double w[Q] = {w0, w1, w1, w1, w1, w1, w1, w2, w2, w2, w2,
                         w2, w2, w2, w2, w2, w2, w2, w2};
constexpr int opp[Q] = {0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15, 18, 17};
constexpr double cs2 = 1.0 / 3.0;  // lattice speed of sound squared
constexpr double cs = 0.57735026918962576451;

// Compile-time helpers so that products with the (0, +-1) velocity components are never
// evaluated (without -ffast-math the compiler may not drop 0*x itself).
// T is double or a GCC vector of doubles (the bulk kernel evaluates several nodes at once).
template <class T>
LBM_INLINE T splat(double x) {
  if constexpr (std::is_same_v<T, double>) {
    return x;
  } else {
    T r;
    for (int l = 0; l < int(sizeof(T) / sizeof(double)); ++l) r[l] = x;
    return r;
  }
}
template <int c, class T>
LBM_INLINE T cmul(T v) {
  if constexpr (c == 0) return splat<T>(-0.0);  // x + (-0.0) == x exactly, folded by the compiler
  else if constexpr (c == 1) return v;
  else return -v;
}
template <int q, class T>
LBM_INLINE T cdot(T x, T y, T z) {
  return cmul<cx[q]>(x) + cmul<cy[q]>(y) + cmul<cz[q]>(z);
}
template <class F, int... I>
LBM_INLINE void static_for_impl(F&& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
// Calls f(std::integral_constant<int, q>) for q = 0 .. N-1 (compile-time unrolled).
template <int N, class F>
LBM_INLINE void static_for(F&& f) {
  static_for_impl(std::forward<F>(f), std::make_integer_sequence<int, N>{});
}

inline constexpr int c(int q, int axis) { return axis == 0 ? cx[q] : (axis == 1 ? cy[q] : cz[q]); }

// Second-order equilibrium f_q^eq(rho, u).
inline double feq(int q, double rho, double ux, double uy, double uz) {
  const double cu = cx[q] * ux + cy[q] * uy + cz[q] * uz;
  const double u2 = ux * ux + uy * uy + uz * uz;
  return w[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * u2);
}

}  // namespace d3q19
}  // namespace lbm
