// Lattice storage: structure-of-arrays populations on a box padded by one ghost layer,
// ONE copy of the distributions streamed in place with the AA pattern (Bailey et al. 2009),
// solid owner and fluid mask.
//
// AA pattern: the state alternates between two layouts (`swapped`):
//   swapped = true  ("post-local" state, after a local step or at start): the post-collision
//                   population f*_p(x) is stored at node x in slot pbar (opposite direction).
//                   The next step is a STREAMING step: node x reads slot qbar at x - c_q
//                   (= f*_q(x - c_q)), collides and writes f*_q(x) into slot q at x + c_q.
//   swapped = false ("post-streaming" state, after a streaming step): f*_p(x) is stored at
//                   node x + c_p in slot p. The next step is a LOCAL step: node x reads slot q
//                   at x, collides and writes f*_q(x) into slot qbar at x.
// In both steps every node reads and writes the same 19 slots, so the update is in place and
// race free. The boundary operators see the state through two index maps (Slots):
//   post(x, p): where f*_p(x) is stored (read by bounce-back, links, fields, refill);
//   pull(x, q): the slot the next step reads as the population arriving at x along c_q
//               (written for the links that cross a ghost or solid node y = x - c_q).
// Both are x + a per-direction constant. With the two-grid pull scheme these were
// post(x,p) = (x, p) and pull(x,q) = (x - c_q, q).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <sys/mman.h>
#include <utility>
#include <vector>

#include "lbm/d3q19.hpp"

namespace lbm {

// 64-byte aligned allocator (SIMD-friendly starts of the population arrays). Blocks of 4 MiB
// or more are 2 MiB aligned and advised as transparent huge pages (MADV_HUGEPAGE; Linux's
// default THP mode is "madvise"): with 4 KiB pages the 19 population arrays of a 1.3 M node
// lattice span 47,000 pages, and the sphere links, which touch them at scattered nodes, then
// miss the TLB on most loads (measured: see plugins/lbm/docs/performance.md).
template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    std::size_t bytes = ((n * sizeof(T) + 63) / 64) * 64;
    if (bytes >= 2 * kHuge) {
      bytes = (bytes + kHuge - 1) / kHuge * kHuge;
      void* p = std::aligned_alloc(kHuge, bytes);
      if (!p) throw std::bad_alloc();
      ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without THP support the pages stay small
      return static_cast<T*>(p);
    }
    void* p = std::aligned_alloc(64, bytes ? bytes : 64);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  // value construction as usual; default construction leaves trivial types uninitialised, so
  // that resize() does not touch the pages (they are first-touched by the kernel's schedule)
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const AlignedAllocator<U>&) const { return false; }
};
using dvector = std::vector<double, AlignedAllocator<double>>;

// Storage type of the populations: double, or float with the CMake option LBM_SINGLE (the
// arithmetic stays double everywhere: values are widened on load and rounded on store).
#ifdef LBM_SINGLE
using pop_t = float;
#else
using pop_t = double;
#endif
using pvector = std::vector<pop_t, AlignedAllocator<pop_t>>;
constexpr const char* kPopulationStorage = sizeof(pop_t) == 4 ? "single (float, f - w stored)" : "double";
// Single-precision storage holds f_q - w_q, the deviation from the fluid at rest (where the flow
// signal is: float's 7 digits of f itself would leave ~1e-8 of noise against deviations of
// 1e-6 .. 1e-3); double storage holds f_q. pop_get / pop_set convert; a copy of a slot, and
// every update that is an affine combination with weights summing to one of populations with the
// same w (bounce-back, moving wall, BFL interpolation, periodic copies), needs no conversion.
constexpr bool kShifted = sizeof(pop_t) == 4;
LBM_INLINE double pop_get(const pop_t* f, long i, int q) {
  if constexpr (kShifted) return double(f[i]) + d3q19::w[q];
  else return f[i];
}
LBM_INLINE void pop_set(pop_t* f, long i, int q, double v) {
  if constexpr (kShifted) f[i] = pop_t(v - d3q19::w[q]);
  else f[i] = v;
}

// Index geometry of the padded box. Interior node (i,j,k), 0 <= i < nx, has padded index
// (i+1) + PX*((j+1) + PY*(k+1)); ghosts are i = -1 and i = nx (same for j, k).
struct Geometry {
  int nx = 0, ny = 0, nz = 0;
  int PX = 0, PY = 0, PZ = 0;
  std::size_t N = 0;  // padded node count
  long off[d3q19::Q] = {};  // padded index offset of c_q
  bool periodic[3] = {true, true, true};

  Geometry() = default;
  Geometry(int nx_, int ny_, int nz_) : nx(nx_), ny(ny_), nz(nz_), PX(nx_ + 2), PY(ny_ + 2), PZ(nz_ + 2) {
    N = std::size_t(PX) * PY * PZ;
    for (int q = 0; q < d3q19::Q; ++q) off[q] = d3q19::cx[q] + long(PX) * (d3q19::cy[q] + long(PY) * d3q19::cz[q]);
  }
  // interior coordinates (i, j, k) of padded index n (inverse of idx)
  void coords(std::size_t n, int& i, int& j, int& k) const {
    i = int(n % std::size_t(PX)) - 1;
    j = int((n / std::size_t(PX)) % std::size_t(PY)) - 1;
    k = int(n / (std::size_t(PX) * PY)) - 1;
  }
  // fn(q, m) for the node m = n + c_q, q = 0 .. 18 (q = 0: n itself), of interior node n, wrapped
  // along periodic axes; neighbours beyond a non-periodic face are skipped
  template <class Fn>
  void for_neighbours(std::size_t n, Fn&& fn) const {
    int i, j, k;
    coords(n, i, j, k);
    for (int q = 0; q < d3q19::Q; ++q) {
      int ii = i + d3q19::cx[q], jj = j + d3q19::cy[q], kk = k + d3q19::cz[q];
      if (wrap(0, ii) && wrap(1, jj) && wrap(2, kk)) fn(q, idx(ii, jj, kk));
    }
  }
  std::size_t idx(int i, int j, int k) const {
    return std::size_t(i + 1) + std::size_t(PX) * (std::size_t(j + 1) + std::size_t(PY) * std::size_t(k + 1));
  }
  int n(int axis) const { return axis == 0 ? nx : (axis == 1 ? ny : nz); }
  long stride(int axis) const { return axis == 0 ? 1 : (axis == 1 ? long(PX) : long(PX) * PY); }  // padded index step
  std::size_t interior() const { return std::size_t(nx) * ny * nz; }
  // Wrap coordinate along a periodic axis; returns false if outside a non-periodic axis.
  bool wrap(int axis, int& v) const {
    const int L = n(axis);
    if (v >= 0 && v < L) return true;
    if (!periodic[axis]) return false;
    v %= L;
    if (v < 0) v += L;
    return true;
  }
};

// z layers are dealt to the OpenMP threads in static chunks of kLayerChunk, by the bulk
// kernel and by the first touch of the population arrays (same pages, same thread)
constexpr int kLayerChunk = 4;

// Index maps of one layout of the AA state (see the top of this file): element offsets
// relative to the padded node index x.
struct Slots {
  long post[d3q19::Q] = {};  // f*_p(x) is at f[x + post[p]]
  long pull[d3q19::Q] = {};  // the population x receives along c_q is read from f[x + pull[q]]
  Slots() = default;
  Slots(const Geometry& g, bool swapped) {
    using namespace d3q19;
    const long N = long(g.N);
    for (int q = 0; q < Q; ++q) {
      post[q] = swapped ? opp[q] * N : q * N + g.off[q];
      pull[q] = swapped ? opp[q] * N - g.off[q] : q * N;
    }
  }
};

// Density (sum of the populations) of node n in the AA layout S.
inline double node_density(const pop_t* f, const Slots& S, std::size_t n) {
  double m = 0.0;
  for (int q = 0; q < d3q19::Q; ++q) m += pop_get(f, long(n) + S.post[q], q);
  return m;
}

struct Lattice {
  Geometry g;
  pvector fA;                       // populations, index q*N + n, in the layout given by `swapped`
  bool swapped = true;              // AA layout of fA (see above); true = next step streams
  std::vector<std::int32_t> owner;  // padded: sphere id owning a solid node, -1 = fluid
  std::vector<std::uint8_t> fluid;  // padded: 1 = fluid node (kernel mask), 0 = solid

  void allocate(const Geometry& geom) {
    g = geom;
    fA = pvector();
    fA.resize(d3q19::Q * g.N);  // uninitialised (see AlignedAllocator::construct)
    first_touch(fA.data(), d3q19::w);  // w_q = w_qbar: the rest state in either layout
    swapped = true;
    owner.assign(g.N, -1);
    fluid.assign(g.N, 1);
  }
  // Writes value[q] into population array q, layer by layer with the kernel's schedule
  // (interior layer k with its thread; the ghost layers with the first / last interior one).
  void first_touch(pop_t* f, const double* value) const {
    const std::size_t layer = std::size_t(g.PX) * g.PY;
#pragma omp parallel for schedule(static, kLayerChunk) if (g.interior() >= 32768)
    for (int k = 0; k < g.nz; ++k) {
      const std::size_t p0 = k == 0 ? 0 : std::size_t(k + 1), p1 = k == g.nz - 1 ? std::size_t(g.PZ) : std::size_t(k + 2);
      for (int q = 0; q < d3q19::Q; ++q)
        for (std::size_t n = p0 * layer; n < p1 * layer; ++n) pop_set(f, long(std::size_t(q) * g.N + n), q, value[q]);
    }
  }
  pop_t* A(int q) { return fA.data() + std::size_t(q) * g.N; }
  const pop_t* A(int q) const { return fA.data() + std::size_t(q) * g.N; }
  Slots slots() const { return Slots(g, swapped); }
  // f*_p(x) of the current state
  double post(std::size_t x, int p) const { return pop_get(fA.data(), long(x) + slots_post(p), p); }
  long slots_post(int p) const {
    const long N = long(g.N);
    return swapped ? d3q19::opp[p] * N : p * N + g.off[p];
  }
};

}  // namespace lbm
