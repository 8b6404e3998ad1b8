// Bulk kernel: fused stream + collide over every interior node, in place (AA pattern, one
// copy of the distributions; layouts in lattice.hpp):
//   streaming step (L.swapped == true):  f_q(x) = F[qbar][x - c_q] -> collide -> F[q][x + c_q]
//   local step     (L.swapped == false): f_q(x) = F[q][x]          -> collide -> F[qbar][x]
// Each node reads and writes the same 19 slots, so no two nodes touch a common slot and the
// inner loop (i fastest) has no loop-carried dependence (omp simd). No boundary branches:
// the values a fluid node receives across a boundary link were written beforehand into its
// pull slots by the boundary operators. Solid nodes are written the rest state w_q
// (arithmetic blend with the fluid mask, no branch), or, with skip_solid (the per-node sphere
// links), not updated at all: each vector starts at the next fluid node of the row, and in a
// vector with fluid and solid lanes the solid lanes store back the values they loaded (each
// node's 19 slots are its own in the step, so what is there is what was loaded); their slots keep
// what the fluid neighbours wrote there, which is what the per-node links read (see
// FusedLinks::same_rows). The caller flips L.swapped afterwards.
// Returns the max u^2 over fluid nodes and the number of fluid nodes with !(u^2 <= abort_u2)
// (which also counts non-finite values).
// Sphere links inside the sweep (FusedLinks, optional): for each layer k with in_sweep[k + 1],
// the links of layer k + 1 are evaluated by the thread that updates layer k, one block of
// kLinkRowBlock rows ahead of the kernel's rows (sphere_boundary.hpp gives the dependencies);
// the layers are then dealt in chunks of kFusedChunk, and in_sweep[k] may be set only for layers
// k that are neither the first nor the last of their chunk (fused_layers()).
// Per-node placement (FusedLinks::same_rows, with skip_solid): for each layer k with
// in_sweep[k], the links of each row block of layer k are evaluated just before the kernel
// updates the same rows, by the same thread. Half-way bounce-back needs no lag once solid nodes
// are not updated: a link x -> x + c_q reads f*_q(x) only, whose slot (post(x, q): slot qbar at
// x in the streaming step, slot q at x + c_q in the local step) belongs in this step to the
// solid node x + c_q, which does not write it; and it writes pull(x, qbar), a slot only x reads
// (before it writes it: each node loads its populations before its stores). Layers go to the
// threads in static chunks of kLayerChunk, as without links.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include <omp.h>

#include "lbm/collision_pieces.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/kernel_isa.hpp"
#include "lbm/lattice.hpp"

namespace lbm {

struct KernelStats {
  double max_u2 = 0.0;
  long n_bad = 0;
};

constexpr int kFusedChunk = 16;    // layers per chunk of the static schedule with fused links
constexpr int kLinkRowBlock = 8;   // rows per block of fused links (measured: 8, 16, a whole layer alike)
struct FusedLinks {
  void (*rows)(const void* ctx, int k, int j0, int j1, int tid) = nullptr;  // links of rows j0 .. j1-1 of layer k
  const void* ctx = nullptr;
  const std::uint8_t* in_sweep = nullptr;  // per layer: 1 = its links are evaluated in the sweep
  bool same_rows = false;  // per-node placement: links of layer k's rows just before their update (above)
};
// The layers whose links the sweep can take: not the first or last of a chunk of kFusedChunk
// (nor the last layer). none = true (a pressure face on x or y, which must see the links of
// every layer before the kernel): no layer.
inline std::vector<std::uint8_t> fused_layers(int nz, bool none) {
  std::vector<std::uint8_t> v(std::size_t(nz), 0);
  for (int k = 0; k < nz && !none; ++k) v[k] = k % kFusedChunk != 0 && k % kFusedChunk != kFusedChunk - 1 && k != nz - 1;
  return v;
}

namespace detail {
// Explicit SIMD with GCC vector extensions: VL nodes per vector (template parameter; the
// instruction set is chosen at run time, kernel_isa.hpp: AVX-512 8, AVX2 4, SSE 2); the
// arithmetic per lane is the scalar code's (same collision template, in pieces: the vector
// path relaxes and stores one pair of populations at a time), the tail of a row runs the
// narrower vector widths and then the scalar instantiation.
template <int VL>
struct Vec {
  typedef double vd __attribute__((vector_size(8 * VL)));
  typedef float vf __attribute__((vector_size(4 * VL)));
  typedef long long vl __attribute__((vector_size(8 * VL)));
};

template <class T>
LBM_INLINE T load(const pop_t* p) {
  if constexpr (std::is_same_v<T, double>) {
    return *p;
  } else if constexpr (std::is_same_v<pop_t, double>) {
    T v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  } else {  // float storage: widen
    typedef typename Vec<int(sizeof(T) / sizeof(double))>::vf vf;
    vf v;
    __builtin_memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, T);
  }
}
template <class T>
LBM_INLINE void store(pop_t* p, T v) {
  if constexpr (std::is_same_v<T, double>) {
    *p = pop_t(v);
  } else if constexpr (std::is_same_v<pop_t, double>) {
    __builtin_memcpy(p, &v, sizeof v);
  } else {  // float storage: round
    typedef typename Vec<int(sizeof(T) / sizeof(double))>::vf vf;
    const vf w = __builtin_convertvector(v, vf);
    __builtin_memcpy(p, &w, sizeof w);
  }
}

// nodes i .. i + lanes(T) - 1 of a row: p[q][i] is read as f_q, f*_q is written to p[qbar][i]
// (in both AA layouts the slot a node writes f*_q to is the one it read f_qbar from, so one
// row pointer per direction serves both: 19 pointers live in the loop instead of 38)
template <class T, bool Skip, class Coll, class Forcing>
LBM_INLINE void collide_nodes(pop_t* const* p, const std::uint8_t* m, int i,
                              const Coll& col, const Forcing& frc, double abort_u2, T& mx, long& nb) {
  using namespace d3q19;
  if constexpr (Skip && std::is_same_v<T, double>) {
    if (m[i] == 0) return;  // solid node: not updated (u2 = 0 counts as neither max nor bad)
  }
  T f[Q];
  static_for<Q>([&](auto Qc) {
    constexpr int q = decltype(Qc)::value;
    f[q] = load<T>(p[q] + i);
    if constexpr (kShifted) f[q] = f[q] + w[q];
  });
  const T rho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8] + f[9] + f[10] + f[11] + f[12] +
                f[13] + f[14] + f[15] + f[16] + f[17] + f[18];
  T jx = f[1] - f[2] + f[7] - f[8] + f[9] - f[10] + f[11] - f[12] + f[13] - f[14];
  T jy = f[3] - f[4] + f[7] - f[8] - f[9] + f[10] + f[15] - f[16] + f[17] - f[18];
  T jz = f[5] - f[6] + f[11] - f[12] - f[13] + f[14] + f[15] - f[16] - f[17] + f[18];
  T Fx, Fy, Fz;
  frc.force(rho, Fx, Fy, Fz);
  if constexpr (Forcing::enabled) {
    jx += 0.5 * Fx;
    jy += 0.5 * Fy;
    jz += 0.5 * Fz;
  }
  const T ir = 1.0 / rho;
  const T ux = jx * ir, uy = jy * ir, uz = jz * ir;
  if constexpr (std::is_same_v<T, double>) {
    col.template collide<Forcing::enabled>(f, rho, ux, uy, uz, Fx, Fy, Fz);
    const bool fl = m[i] != 0;
    static_for<Q>([&](auto Qc) {
      constexpr int q = decltype(Qc)::value;
      p[opp[q]][i] = pop_t(kShifted ? (fl ? f[q] - w[q] : 0.0) : (fl ? f[q] : w[q]));
    });
    const double u2 = fl ? (ux * ux + uy * uy + uz * uz) : 0.0;
    mx = u2 > mx ? u2 : mx;
    nb += !(u2 <= abort_u2);
  } else {
    constexpr int VL = int(sizeof(T) / sizeof(double));
    typedef typename Vec<VL>::vl vl;
    vl mi;
    for (int l = 0; l < VL; ++l) mi[l] = m[i + l];
    const vl fl = mi != 0;  // -1 = fluid lane
    // the collision pair by pair: each pair is loaded again (from L1: the moments just read
    // it), relaxed and stored before the next, so that only the moments stay live (the 19
    // populations kept in registers across the whole collision spill on x86-64)
    const auto pre = collision_prepare<Forcing::enabled>(rho, ux, uy, uz, Fx, Fy, Fz);
    // put(q, v, old): f*_q = v into slot p[qbar] + i; old = the raw value loaded from that slot
    // (Skip: what solid lanes store back)
    const auto put = [&](auto Qc, T v, T old) {
      constexpr int q = decltype(Qc)::value;
      if constexpr (Skip) store<T>(p[opp[q]] + i, fl ? (kShifted ? T(v - w[q]) : v) : old);
      else if constexpr (kShifted) store<T>(p[opp[q]] + i, fl ? T(v - w[q]) : splat<T>(0.0));
      else store<T>(p[opp[q]] + i, fl ? v : splat<T>(w[q]));
    };
    const auto raw = [&](auto Qc) { return load<T>(p[decltype(Qc)::value] + i); };  // as stored
    const auto shift = [&](auto Qc, T v) {
      if constexpr (kShifted) v = v + w[decltype(Qc)::value];
      return v;
    };
    {
      const std::integral_constant<int, 0> Q0;
      const T r0 = raw(Q0);
      T f0 = shift(Q0, r0);
      col.template rest<Forcing::enabled>(f0, pre);
      put(Q0, f0, r0);
    }
    static_for<9>([&](auto P) {
      constexpr int q = 2 * decltype(P)::value + 1;
      const std::integral_constant<int, q> Qa;
      const std::integral_constant<int, q + 1> Qb;
      const T rq = raw(Qa), rb = raw(Qb);
      T fq = shift(Qa, rq);
      T fb = shift(Qb, rb);
      col.template pair<Forcing::enabled, q>(fq, fb, pre);
      put(Qa, fq, rb);  // f*_q goes where f_qbar was read, and vice versa
      put(Qb, fb, rq);
    });
    const T u2 = fl ? T(ux * ux + uy * uy + uz * uz) : splat<T>(0.0);
    mx = u2 > mx ? u2 : mx;
    const vl ok = u2 <= abort_u2;  // false for NaN
    for (int l = 0; l < VL; ++l) nb += ok[l] == 0;
  }
}

template <int VL, bool Skip, class Coll, class Forcing>
LBM_INLINE void collide_row(pop_t* const* p_in, const std::uint8_t* __restrict__ m, int nx,
                            const Coll& col, const Forcing& frc, double abort_u2, double& maxu2, long& nbad) {
  using namespace d3q19;
  typedef typename Vec<VL>::vd vd;
  pop_t* p[Q];
  for (int q = 0; q < Q; ++q) p[q] = p_in[q];
  vd mxv = splat<vd>(0.0);
  double mx = maxu2;
  long nb = nbad;
  int i = 0;
  if constexpr (Skip) {
    // solid nodes are not updated: each vector starts at the next fluid node (its solid lanes
    // store back what they loaded), so runs of solid nodes cost nothing
    for (;;) {
      while (i < nx && m[i] == 0) ++i;
      if (i + VL > nx) break;
      collide_nodes<vd, Skip>(p, m, i, col, frc, abort_u2, mxv, nb);
      i += VL;
    }
  } else {
    for (; i + VL <= nx; i += VL) collide_nodes<vd, Skip>(p, m, i, col, frc, abort_u2, mxv, nb);
  }
  // the rest of the row in narrower vectors (VL/2, VL/4 lanes), then scalar: a scalar node
  // costs nearly a full vector, and rows of e.g. 60 nodes leave 4 after the 8-lane vectors
  if constexpr (VL >= 8) {
    typedef typename Vec<VL / 2>::vd vh;
    if constexpr (Skip) {
      while (i < nx && m[i] == 0) ++i;
    }
    if (i + VL / 2 <= nx) {
      vh mh = splat<vh>(0.0);
      collide_nodes<vh, Skip>(p, m, i, col, frc, abort_u2, mh, nb);
      for (int l = 0; l < VL / 2; ++l) mx = mh[l] > mx ? mh[l] : mx;
      i += VL / 2;
    }
  }
  if constexpr (VL >= 4) {
    typedef typename Vec<2>::vd v2;
    if constexpr (Skip) {
      while (i < nx && m[i] == 0) ++i;
    }
    if (i + 2 <= nx) {
      v2 m2 = splat<v2>(0.0);
      collide_nodes<v2, Skip>(p, m, i, col, frc, abort_u2, m2, nb);
      for (int l = 0; l < 2; ++l) mx = m2[l] > mx ? m2[l] : mx;
      i += 2;
    }
  }
  for (; i < nx; ++i) collide_nodes<double, Skip>(p, m, i, col, frc, abort_u2, mx, nb);
  for (int l = 0; l < VL; ++l) mx = mxv[l] > mx ? mxv[l] : mx;
  maxu2 = mx;
  nbad = nb;
}

// One z layer of the kernel (all rows j); soff: read offset per direction (the write offset of
// direction q is soff[qbar]).
struct LayerArgs {
  pop_t* F;
  const std::uint8_t* mask;
  const long* soff;
  const Geometry* g;
  double abort_u2;
  const FusedLinks* links;  // null: no links in the sweep
};
template <int VL, bool Skip, class Coll, class Forcing>
LBM_INLINE void layer(const LayerArgs& a, const Coll& col, const Forcing& frc, int k, int tid, double& maxu2,
                      long& nbad) {
  using namespace d3q19;
  const int ny = a.g->ny;
  const FusedLinks* fl = a.links;
  const bool fuse = fl && !fl->same_rows && k + 1 < a.g->nz && fl->in_sweep[k + 1];
  const bool here = fl && fl->same_rows && fl->in_sweep[k];  // per-node placement
  constexpr int B = kLinkRowBlock;
  if (fuse) fl->rows(fl->ctx, k + 1, 0, B < ny ? B : ny, tid);
  for (int j0 = 0; j0 < ny; j0 += B) {
    const int j1 = j0 + B < ny ? j0 + B : ny;
    if (fuse && j1 < ny) fl->rows(fl->ctx, k + 1, j1, j1 + B < ny ? j1 + B : ny, tid);  // one block ahead
    if (here) fl->rows(fl->ctx, k, j0, j1, tid);  // the links of these rows, then their update
    for (int j = j0; j < j1; ++j) {
      const long base = long(a.g->idx(0, j, k));
      pop_t* p[Q];
      for (int q = 0; q < Q; ++q) p[q] = a.F + base + a.soff[q];
      collide_row<VL, Skip>(p, a.mask + base, a.g->nx, col, frc, a.abort_u2, maxu2, nbad);
    }
  }
}
// The layer kernel compiled for each instruction set (function attributes, not -march, so
// that nothing else of the library uses the wider instructions). x86-64-v2 is the baseline.
template <bool Skip, class Coll, class Forcing>
__attribute__((target("arch=x86-64-v4"))) void layer_v4(const LayerArgs& a, const Coll& col, const Forcing& frc,
                                                         int k, int tid, double& maxu2, long& nbad) {
  layer<8, Skip>(a, col, frc, k, tid, maxu2, nbad);
}
template <bool Skip, class Coll, class Forcing>
__attribute__((target("arch=x86-64-v3"))) void layer_v3(const LayerArgs& a, const Coll& col, const Forcing& frc,
                                                         int k, int tid, double& maxu2, long& nbad) {
  layer<4, Skip>(a, col, frc, k, tid, maxu2, nbad);
}
template <bool Skip, class Coll, class Forcing>
void layer_v2(const LayerArgs& a, const Coll& col, const Forcing& frc, int k, int tid, double& maxu2, long& nbad) {
  layer<2, Skip>(a, col, frc, k, tid, maxu2, nbad);
}
}  // namespace detail

// Layers are dealt to the threads in static chunks of kLayerChunk (lattice.hpp; balances
// boundary work concentrated in a bed, same as the first touch of the populations), or of
// kFusedChunk with links in the sweep one layer ahead (links: may be null). skip_solid: solid
// nodes are not updated (required by, and only used with, the per-node links; see the top).
// The instruction set is the one kernel_isa() chose (once per process).
template <class Coll, class Forcing>
KernelStats stream_collide(Lattice& L, const Coll& col, const Forcing& frc, double abort_u2,
                           const FusedLinks* links = nullptr, bool skip_solid = false) {
  using namespace d3q19;
  const Geometry& g = L.g;
  const long N = long(g.N);
  const bool streaming = L.swapped;
  long soff[Q];  // read offsets relative to the node index; f*_q is written at soff[qbar]
  for (int q = 0; q < Q; ++q) {
    soff[q] = streaming ? opp[q] * N - g.off[q] : q * N;
  }
  const detail::LayerArgs a{L.fA.data(), L.fluid.data(), soff, &g, abort_u2, links};
  typedef void (*LayerFn)(const detail::LayerArgs&, const Coll&, const Forcing&, int, int, double&, long&);
  const LayerFn fn = skip_solid ? pick_isa<LayerFn>(&detail::layer_v4<true, Coll, Forcing>,
                                                    &detail::layer_v3<true, Coll, Forcing>,
                                                    &detail::layer_v2<true, Coll, Forcing>)
                                : pick_isa<LayerFn>(&detail::layer_v4<false, Coll, Forcing>,
                                                    &detail::layer_v3<false, Coll, Forcing>,
                                                    &detail::layer_v2<false, Coll, Forcing>);
  double maxu2 = 0.0;
  long nbad = 0;
  const int chunk = links && !links->same_rows ? kFusedChunk : kLayerChunk;
#pragma omp parallel for schedule(static, chunk) reduction(max : maxu2) reduction(+ : nbad) if (g.interior() >= 32768)
  for (int k = 0; k < g.nz; ++k) fn(a, col, frc, k, omp_get_thread_num(), maxu2, nbad);
  KernelStats st;
  st.max_u2 = maxu2;
  st.n_bad = nbad;
  return st;
}

}  // namespace lbm
