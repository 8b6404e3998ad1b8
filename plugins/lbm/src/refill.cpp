#include "lbm/refill.hpp"

#include <algorithm>
#include <cmath>

#include "lbm/d3q19.hpp"

namespace lbm {

namespace {
// fn(m) for every fluid (owner -1) node m among the 18 neighbours of interior node n
template <class Fn>
inline void for_fluid_neighbours(const Lattice& L, std::size_t n, Fn&& fn) {
  L.g.for_neighbours(n, [&](int q, std::size_t m) {
    if (q > 0 && L.owner[m] == -1) fn(m);
  });
}
inline void add_rest_mass(pop_t* f, const Slots& SL, std::size_t n, double dm) {
  for (int q = 0; q < d3q19::Q; ++q)
    pop_set(f, long(n) + SL.post[q], q, pop_get(f, long(n) + SL.post[q], q) + d3q19::w[q] * dm);
}
}  // namespace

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
    int i, j, k;
    g.coords(n, i, j, k);
    double rs = 0.0;
    int cnt = 0;
    for_fluid_neighbours(L, n, [&](std::size_t m) {
      rs += node_density(f, SL, m);
      ++cnt;
    });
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

void covered_excess_mass(const Lattice& L, const std::vector<std::size_t>& covered, std::size_t n_spheres,
                         std::vector<double>& mc) {
  mc.assign(n_spheres, 0.0);
  const Slots SL = L.slots();
  for (const std::size_t n : covered) {
    const std::int32_t s = L.owner[n];
    if (s >= 0 && std::size_t(s) < n_spheres) mc[std::size_t(s)] += node_density(L.fA.data(), SL, n) - 1.0;
  }
}

void balance_footprint_mass(Lattice& L, const std::vector<ClearedNode>& uncovered,
                            const std::vector<std::size_t>& covered, const std::vector<double>& mc) {
  const std::size_t ns = mc.size();
  if (ns == 0 || (uncovered.empty() && covered.empty())) return;
  pop_t* f = L.fA.data();
  const Slots SL = L.slots();
  std::vector<double> dm(mc);
  std::vector<int> cnt(ns, 0);  // target nodes per sphere (a node may count twice: it then gets two shares)
  for (const ClearedNode& c : uncovered)
    if (c.owner >= 0 && std::size_t(c.owner) < ns) {
      dm[std::size_t(c.owner)] -= node_density(f, SL, c.node) - 1.0;
      ++cnt[std::size_t(c.owner)];
    }
  for (const std::size_t n : covered) {
    const std::int32_t s = L.owner[n];
    if (s >= 0 && std::size_t(s) < ns) for_fluid_neighbours(L, n, [&](std::size_t) { ++cnt[std::size_t(s)]; });
  }
  for (std::size_t s = 0; s < ns; ++s) dm[s] = cnt[s] > 0 ? dm[s] / cnt[s] : 0.0;  // share per target
  for (const ClearedNode& c : uncovered)
    if (c.owner >= 0 && std::size_t(c.owner) < ns && dm[std::size_t(c.owner)] != 0.0)
      add_rest_mass(f, SL, c.node, dm[std::size_t(c.owner)]);
  for (const std::size_t n : covered) {
    const std::int32_t s = L.owner[n];
    if (s >= 0 && std::size_t(s) < ns && dm[std::size_t(s)] != 0.0)
      for_fluid_neighbours(L, n, [&](std::size_t m) { add_rest_mass(f, SL, m, dm[std::size_t(s)]); });
  }
}

}  // namespace lbm
