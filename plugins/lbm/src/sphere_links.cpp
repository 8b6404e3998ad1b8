#include "lbm/sphere_links.hpp"

#include "lbm/d3q19.hpp"

namespace lbm {

void build_link_masks(const Lattice& L, std::vector<std::uint32_t>& mask) {
  const Geometry& g = L.g;
  mask.assign(g.N, 0u);
#pragma omp parallel for schedule(static) if (g.interior() >= 32768)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const std::size_t base = g.idx(0, j, k);
      for (int i = 0; i < g.nx; ++i) mask[base + i] = link_mask(L, base + i);
    }
}

namespace {
inline void refresh_around(const Lattice& L, std::size_t n, std::uint32_t* mask) {
  // several threads may refresh the same node: they store the same value
  L.g.for_neighbours(n, [&](int, std::size_t m) { __atomic_store_n(mask + m, link_mask(L, m), __ATOMIC_RELAXED); });
}
}  // namespace

void update_link_masks(const Lattice& L, const std::vector<ClearedNode>& uncovered,
                       const std::vector<std::size_t>& covered, std::vector<std::uint32_t>& mask) {
  std::uint32_t* mk = mask.data();
  const long nu = long(uncovered.size()), nc = long(covered.size());
#pragma omp parallel if (nu + nc >= 512)
  {
#pragma omp for schedule(static) nowait
    for (long t = 0; t < nu; ++t) refresh_around(L, uncovered[t].node, mk);
#pragma omp for schedule(static)
    for (long t = 0; t < nc; ++t) refresh_around(L, covered[t], mk);
  }
}

std::size_t count_links(const Lattice& L, const std::vector<std::uint32_t>& mask) {
  const Geometry& g = L.g;
  long c = 0;
  if (mask.size() != g.N) return 0;
#pragma omp parallel for schedule(static) reduction(+ : c) if (g.interior() >= 32768)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const std::size_t base = g.idx(0, j, k);
      for (int i = 0; i < g.nx; ++i) c += __builtin_popcount(mask[base + i]);
    }
  return std::size_t(c);
}

}  // namespace lbm
