#include "lbm/refill.hpp"

#include <cmath>

#include "lbm/d3q19.hpp"

namespace lbm {

void refill_uncovered(Lattice& L, const SphereSet& spheres, const std::vector<ClearedNode>& uncovered) {
  using namespace d3q19;
  const Geometry& g = L.g;
  pop_t* f = L.fA.data();
  const Slots SL = L.slots();  // read and write f*_q(x) of the current AA layout
  const long nu = long(uncovered.size());
  for (const ClearedNode& c : uncovered) L.owner[c.node] = -2;  // mark: not a source of density
  // each node reads only fluid (owner -1) neighbours and writes itself: independent
#pragma omp parallel for schedule(static) if (nu >= 256)
  for (long t = 0; t < nu; ++t) {
    const ClearedNode& c = uncovered[t];
    const std::size_t n = c.node;
    // interior coordinates of n
    const std::size_t pi = n % g.PX, pj = (n / g.PX) % g.PY, pk = n / (std::size_t(g.PX) * g.PY);
    const int i = int(pi) - 1, j = int(pj) - 1, k = int(pk) - 1;
    double rs = 0.0;
    int cnt = 0;
    for (int q = 1; q < Q; ++q) {
      int ii = i + cx[q], jj = j + cy[q], kk = k + cz[q];
      if (!g.wrap(0, ii) || !g.wrap(1, jj) || !g.wrap(2, kk)) continue;
      const std::size_t m = g.idx(ii, jj, kk);
      if (L.owner[m] != -1) continue;
      double r = 0.0;
      for (int p = 0; p < Q; ++p) r += pop_get(f, long(m) + SL.post[p], p);
      rs += r;
      ++cnt;
    }
    const double rho = cnt ? rs / cnt : 1.0;
    const Sphere& S = spheres[c.owner];
    double d[3] = {(i + 0.5) - S.x[0], (j + 0.5) - S.x[1], (k + 0.5) - S.x[2]};
    for (int a = 0; a < 3; ++a)
      if (g.periodic[a]) d[a] -= g.n(a) * std::nearbyint(d[a] / g.n(a));
    double u[3];
    S.surface_velocity(d, u);
    for (int q = 0; q < Q; ++q) pop_set(f, long(n) + SL.post[q], q, feq(q, rho, u[0], u[1], u[2]));
  }
  for (const ClearedNode& c : uncovered) L.owner[c.node] = -1;
}

}  // namespace lbm
