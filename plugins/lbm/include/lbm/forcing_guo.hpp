// Body-force operators used by the bulk kernel (chosen once at setup, template parameter).
// Guo, Zheng & Shi (2002): u = (sum_q f_q c_q + F/2)/rho and the source
//   S_q = w_q [ 3 c_q.F + 9 (c_q.u)(c_q.F) - 3 u.F ],
// added by the collision operator with the factors (1 - omega/2) (BGK) or
// (1 - omega+/2) on its even and (1 - omega-/2) on its odd part (TRT).
// The force density is F = rho_local * a, a = body acceleration in lattice units.
#pragma once
#include "lbm/d3q19.hpp"

namespace lbm {

struct ForcingNone {
  static constexpr bool enabled = false;
  template <class T>
  LBM_INLINE void force(T /*rho*/, T& Fx, T& Fy, T& Fz) const {
    Fx = Fy = Fz = d3q19::splat<T>(0.0);
  }
};

struct ForcingGuo {
  static constexpr bool enabled = true;
  double ax = 0.0, ay = 0.0, az = 0.0;  // lattice acceleration
  template <class T>
  LBM_INLINE void force(T rho, T& Fx, T& Fy, T& Fz) const {
    Fx = rho * ax;
    Fy = rho * ay;
    Fz = rho * az;
  }
};

}  // namespace lbm
