#include "lbm/sphere_boundary.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lbm/bounce_back_sphere.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/interpolated_bounce_back.hpp"
#include "lbm/kernel_isa.hpp"
#include "lbm/momentum_exchange.hpp"
#include "lbm/per_node_links.hpp"

namespace lbm {

namespace {
// Per-thread scratch of the layer pass: the fluid nodes of the layer that have links (padded
// index, mask, i, j), then the links of one direction q.
struct LayerScratch {
  std::vector<long> node;         // padded index
  std::vector<std::int32_t> link;  // index into node: the links of one direction
  std::vector<std::uint32_t> mask;
  std::vector<double> xi, xj;  // node coordinates i + 1/2, j + 1/2
  std::vector<int> todo;       // apply_sphere_links: the layers of the separate pass
  void reserve(std::size_t n) {
    if (node.size() >= n) return;
    node.resize(n);
    link.resize(n);
    mask.resize(n);
    xi.resize(n);
    xj.resize(n);
  }
};
LayerScratch& layer_scratch() {
  static thread_local LayerScratch s;
  return s;
}

// The indices t (in order) of the masks with bit q set; returns their number.
int list_direction(const std::uint32_t* __restrict__ mask, int n, int q, std::int32_t* __restrict__ out) {
  int nl = 0;
  for (int t = 0; t < n; ++t) {  // branch-free
    out[nl] = t;
    nl += int((mask[t] >> q) & 1u);
  }
  return nl;
}
// The same with AVX-512, 16 masks at a time (compress-store of the selected indices).
__attribute__((target("arch=x86-64-v4"))) int list_direction_v4(const std::uint32_t* __restrict__ mask, int n, int q,
                                                                 std::int32_t* __restrict__ out) {
  const __m512i bit = _mm512_set1_epi32(int(1u << q));
  const __m512i step = _mm512_set1_epi32(16);
  __m512i idx = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  int nl = 0, t = 0;
  for (; t + 16 <= n; t += 16) {
    const __mmask16 sel = _mm512_test_epi32_mask(_mm512_loadu_si512(mask + t), bit);
    _mm512_mask_compressstoreu_epi32(out + nl, sel, idx);
    nl += __builtin_popcount(unsigned(sel));
    idx = _mm512_add_epi32(idx, step);
  }
  if (t < n) {
    const __mmask16 valid = __mmask16((1u << (n - t)) - 1u);
    const __mmask16 sel = _mm512_mask_test_epi32_mask(valid, _mm512_maskz_loadu_epi32(valid, mask + t), bit);
    _mm512_mask_compressstoreu_epi32(out + nl, sel, idx);
    nl += __builtin_popcount(unsigned(sel));
  }
  return nl;
}

// Stage 3's sums with AVX-512: O holds, per batch of links, 8 rows of kB values (Fx Fy Fz Tx Ty Tz,
// BFL excess, 1); 8 links at a time are transposed in registers (8 x 8 doubles, 24 shuffles) and
// each link's 8 values are added to its sphere's 64-byte accumulator with one vector load, add
// and store (the scalar form: 8 loads, 8 adds and 8 stores per link). Same additions in the same
// (link) order: the sums are bitwise those of the scalar loop. acc: 64-byte aligned.
__attribute__((target("arch=x86-64-v4"))) void sum_links_v4(double* __restrict__ acc,
                                                            const std::int32_t* __restrict__ ls,
                                                            const double* __restrict__ O, int stride, int nb) {
  constexpr int kA = SphereLinkRows::kAcc;
  static_assert(kA == 8, "one zmm per sphere accumulator");
  int b = 0;
  for (; b + 8 <= nb; b += 8) {
    __m512d r[8];
    for (int m = 0; m < 8; ++m) r[m] = _mm512_load_pd(O + m * stride + b);
    // t[2p] (links 0 2 4 6) and t[2p+1] (links 1 3 5 7): rows 2p, 2p+1 interleaved
    __m512d t[8];
    for (int p2 = 0; p2 < 4; ++p2) {
      t[2 * p2] = _mm512_unpacklo_pd(r[2 * p2], r[2 * p2 + 1]);
      t[2 * p2 + 1] = _mm512_unpackhi_pd(r[2 * p2], r[2 * p2 + 1]);
    }
    __m512d v[8];  // v[j]: link b + j, its 8 values in row order
    for (int odd = 0; odd < 2; ++odd) {
      const __m512d s0 = _mm512_shuffle_f64x2(t[odd], t[2 + odd], _MM_SHUFFLE(2, 0, 2, 0));
      const __m512d s1 = _mm512_shuffle_f64x2(t[4 + odd], t[6 + odd], _MM_SHUFFLE(2, 0, 2, 0));
      const __m512d s2 = _mm512_shuffle_f64x2(t[odd], t[2 + odd], _MM_SHUFFLE(3, 1, 3, 1));
      const __m512d s3 = _mm512_shuffle_f64x2(t[4 + odd], t[6 + odd], _MM_SHUFFLE(3, 1, 3, 1));
      v[0 + odd] = _mm512_shuffle_f64x2(s0, s1, _MM_SHUFFLE(2, 0, 2, 0));
      v[4 + odd] = _mm512_shuffle_f64x2(s0, s1, _MM_SHUFFLE(3, 1, 3, 1));
      v[2 + odd] = _mm512_shuffle_f64x2(s2, s3, _MM_SHUFFLE(2, 0, 2, 0));
      v[6 + odd] = _mm512_shuffle_f64x2(s2, s3, _MM_SHUFFLE(3, 1, 3, 1));
    }
    for (int j = 0; j < 8; ++j) {
      double* A = acc + kA * ls[b + j];
      _mm512_store_pd(A, _mm512_add_pd(_mm512_load_pd(A), v[j]));
    }
  }
  for (; b < nb; ++b) {
    double* A = acc + kA * ls[b];
    for (int m = 0; m < 8; ++m) A[m] += O[m * stride + b];
  }
}

// All links of the fluid nodes of rows j0 .. j1 - 1 of z layer k; acc: Fx Fy Fz Tx Ty Tz (BFL: excess, count) per
// sphere (this thread). The links are taken direction by direction: (1) the nodes of the rows
// that have links are listed once; then per direction q (2) the nodes with bit q are listed in
// node order (list_direction: AVX-512 compress-store where the CPU has it) and, per batch of 64 links, (2a) the owners of their solid neighbours are looked
// up, (2b) every link is evaluated in a loop without branches (SIMD, one lane per link, the
// sphere data and populations gathered in the loop; c_q and the weights are loop invariants),
// (3) the bounced populations are stored and the momentum exchanged is summed per sphere, in
// link order (deterministic). Per direction the populations read and written lie in a few
// arrays at fixed offsets from the node, so a batch walks a handful of streams through memory
// instead of all 19 arrays at once (1.4x / 2.3x faster than the node-by-node order on a
// Skylake-SP with 1 / 2 threads, docs/performance.md). With BFL each link's incoming population is lowered by its sphere's mass
// shift (bfl_mass_balance.hpp) and the excess over half-way and the link count are summed per
// sphere. Stage 2 only reads slots that no link writes (f*_q at fluid nodes; the value read at
// a solid x - c_q is discarded), so the order of the links changes no population.
template <bool interp, bool wide>
LBM_INLINE void apply_rows_impl(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* __restrict__ acc) {
  constexpr int kA = SphereLinkRows::kAcc;
  using namespace d3q19;
  const Geometry& g = *c.g;
  const pop_t* __restrict__ f = c.f;
  pop_t* __restrict__ fw = c.f;
  const std::int32_t* __restrict__ own = c.own;
  const SphereLinkRows::Tab& T = c.tab;
  const SphereLinkRows::SoA& S = c.soa;
  LayerScratch& W = layer_scratch();
  W.reserve(std::size_t(g.nx) * g.ny);
  // (1) the nodes of rows j0 .. j1 - 1 with links
  int nn = 0;
  for (int j = j0; j < j1; ++j) {
    const long base = long(g.idx(0, j, k));
    const std::uint32_t* mk = c.mk + base;
    for (int i = 0; i < g.nx; ++i) {
      const std::uint32_t m = mk[i];
      W.node[nn] = base + i;
      W.mask[nn] = m;
      W.xi[nn] = i + 0.5;
      W.xj[nn] = j + 0.5;
      nn += m != 0u;
    }
  }
  if (nn == 0) return;
  const double pz = k + 0.5;
  const double inf = __builtin_inf();
  const double hw0 = c.per[0] ? c.hL[0] : inf, hw1 = c.per[1] ? c.hL[1] : inf, hw2 = c.per[2] ? c.hL[2] : inf;
  const double L0 = c.Ln[0], L1 = c.Ln[1], L2 = c.Ln[2];
  constexpr int kB = 64;  // links per batch of the SIMD stage
  // outputs of the SIMD stage
  alignas(64) double OF[kB];
  alignas(64) double O[kA][kB];  // per link: Fx Fy Fz Tx Ty Tz, BFL excess, 1 (the link count)
  double *OX = O[0], *OY = O[1], *OZ = O[2], *TX = O[3], *TY = O[4], *TZ = O[5], *OD = O[6];
  std::fill(O[6], O[6] + kB, 0.0);
  std::fill(O[7], O[7] + kB, interp ? 1.0 : 0.0);
  std::int32_t ls[kB], tt[kB], xs[kB];  // owner, node (index into W), padded index (< 2^31: Fluid checks)
  for (int q = 1; q < Q; ++q) {
    // (2) the links of direction q, in node order
    const int nl = wide ? list_direction_v4(W.mask.data(), nn, q, W.link.data())
                        : list_direction(W.mask.data(), nn, q, W.link.data());
    const long oq = T.off[q], pq = T.post[q], pqb = T.postb[q], wq = T.pullb[q];
    const double c0 = T.cx[q], c1 = T.cy[q], c2 = T.cz[q], ccq = T.cc[q], iccq = T.icc[q];
    const double w6 = T.w6[q], w2 = T.w2[q];
    for (int l0 = 0; l0 < nl; l0 += kB) {
      const int nb = std::min(kB, nl - l0);
      const std::int32_t* ts = W.link.data() + l0;
      // (2a) the nodes and the owners of their solid neighbours
      for (int b = 0; b < nb; ++b) {
        const int t = ts[b];
        const long x = W.node[t];
        xs[b] = std::int32_t(x);
        tt[b] = t;
        ls[b] = own[x + oq];
      }
      // (2b) arithmetic, one SIMD lane per link, no branches (the sphere data are gathered here)
#pragma omp simd
      for (int b = 0; b < nb; ++b) {
        const int s = ls[b], t = tt[b];
        const long x = xs[b];
        // node - centre, minimum image (hw = L/2 along periodic axes, +inf along the others)
        double d0 = W.xi[t] - S.x[s], d1 = W.xj[t] - S.y[s], d2 = pz - S.z[s];
        d0 += (d0 < -hw0 ? L0 : 0.0) - (d0 > hw0 ? L0 : 0.0);
        d1 += (d1 < -hw1 ? L1 : 0.0) - (d1 > hw1 ? L1 : 0.0);
        d2 += (d2 < -hw2 ? L2 : 0.0) - (d2 > hw2 ? L2 : 0.0);
        const double rr = d0 * d0 + d1 * d1 + d2 * d2 - S.r2[s];
        // link fraction: first crossing of x + t c_q with the sphere surface (|c_q|^2 = 1 or 2)
        const double dc = d0 * c0 + d1 * c1 + d2 * c2;
        double disc = dc * dc - ccq * rr;
        disc = disc < 0 ? 0 : disc;
        double qf = (-dc - std::sqrt(disc)) * iccq;
        qf = qf > 1e-6 ? qf : 1e-6;  // also catches NaN
        qf = qf > 1.0 ? 1.0 : qf;
        const double r0 = d0 + qf * c0, r1 = d1 + qf * c1, r2 = d2 + qf * c2;  // boundary point - centre
        // wall velocity (zero for fixed spheres: their v, w are stored as zero)
        const double wx = S.wx[s], wy = S.wy[s], wz = S.wz[s];
        const double u0 = S.vx[s] + wy * r2 - wz * r1;
        const double u1 = S.vy[s] + wz * r0 - wx * r2;
        const double u2 = S.vz[s] + wx * r1 - wy * r0;
        const double cu = c0 * u0 + c1 * u1 + c2 * u2;
        const double fq = pop_get(f, x + pq, q);  // f*_q(x)
        const double fbb = fq - w6 * cu;  // half-way bounce-back (bounce_back_incoming)
        double fin = fbb;
        if constexpr (interp) {
          // BFL (interpolated_bounce_back.hpp, same expressions)
          const double i2q = 0.5 / qf;
          const double fqb = pop_get(f, x + pqb, q);     // f*_qbar(x) (w_qbar = w_q)
          const double fxm = pop_get(f, x - oq + pq, q);  // f*_q(x - c_q) (a valid slot; used if fluid)
          const bool low = own[x - oq] == -1;             // x - c_q is a fluid node
          const double hi = i2q * (fq - w6 * cu) + (2.0 * qf - 1.0) * i2q * fqb;
          const double lo = 2.0 * qf * fq + (1.0 - 2.0 * qf) * fxm - w6 * cu;
          const double flo = low ? lo : fbb;
          fin = qf >= 0.5 ? hi : flo;
          OD[b] = fin - fbb;  // BFL's mass excess over half-way on this link
          fin -= S.shift[s];  // less the sphere's share of the excess not yet taken out
        }
        // momentum exchange (momentum_exchange.hpp), force on the sphere, less the reference
        // pressure's share 2 w_q rho0 c_q (rho0 = 1): exactly zero summed over a sphere wetted
        // all round, it removes the push of p0 on surface hidden by a contact (see there)
        const double sm = fq + fin - w2, df = fq - fin;
        const double fx = c0 * sm - u0 * df, fy = c1 * sm - u1 * df, fz = c2 * sm - u2 * df;
        OF[b] = fin;
        OX[b] = fx;
        OY[b] = fy;
        OZ[b] = fz;
        TX[b] = r1 * fz - r2 * fy;
        TY[b] = r2 * fx - r0 * fz;
        TZ[b] = r0 * fy - r1 * fx;
      }
      // (3) stores and sums per sphere, in link order
      for (int b = 0; b < nb; ++b) pop_set(fw, xs[b] + wq, opp[q], OF[b]);  // the slot x pulls along qbar
      if constexpr (wide) {
        sum_links_v4(acc, ls, O[0], kB, nb);
      } else {
        for (int b = 0; b < nb; ++b) {
          double* A = acc + kA * ls[b];
          A[0] += OX[b];
          A[1] += OY[b];
          A[2] += OZ[b];
          A[3] += TX[b];
          A[4] += TY[b];
          A[5] += TZ[b];
          if constexpr (interp) {
            A[6] += OD[b];
            A[7] += 1.0;
          }
        }
      }
    }
  }
}
// compiled for each instruction set (as the bulk kernel, kernel_isa.hpp)
__attribute__((target("arch=x86-64-v4"))) void apply_rows_v4(const SphereLinkRows::Ctx& c, int k, int j0, int j1,
                                                             double* acc) {
  if (c.interpolated) apply_rows_impl<true, true>(c, k, j0, j1, acc);
  else apply_rows_impl<false, true>(c, k, j0, j1, acc);
}
__attribute__((target("arch=x86-64-v3"))) void apply_rows_v3(const SphereLinkRows::Ctx& c, int k, int j0, int j1,
                                                             double* acc) {
  if (c.interpolated) apply_rows_impl<true, false>(c, k, j0, j1, acc);
  else apply_rows_impl<false, false>(c, k, j0, j1, acc);
}
void apply_rows_v2(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* acc) {
  if (c.interpolated) apply_rows_impl<true, false>(c, k, j0, j1, acc);
  else apply_rows_impl<false, false>(c, k, j0, j1, acc);
}
}  // namespace

void SphereLinkRows::setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                           bool interpolated, const double* bfl_shift, std::vector<double>& work_, int nthreads,
                           bool per_node) {
  const Geometry& g = L.g;
  ns = spheres.size();
  active = ns > 0 && mask.size() == g.N;
  c.f = L.fA.data();
  c.own = L.owner.data();
  c.mk = mask.data();
  c.g = &g;
  c.interpolated = interpolated;
  const Slots SL = L.slots();  // AA layout of the populations at the time of setup
  for (int q = 0; q < d3q19::Q; ++q) {
    using namespace d3q19;
    Tab& T = c.tab;
    T.off[q] = g.off[q];
    T.post[q] = SL.post[q];
    T.postb[q] = SL.post[opp[q]];
    T.pullb[q] = SL.pull[opp[q]];
    T.cx[q] = cx[q];
    T.cy[q] = cy[q];
    T.cz[q] = cz[q];
    const int cc = cx[q] * cx[q] + cy[q] * cy[q] + cz[q] * cz[q];
    T.cc[q] = cc;
    T.icc[q] = cc ? 1.0 / cc : 0.0;
    T.w6[q] = 6.0 * w[q];
    T.w2[q] = 2.0 * w[q];
  }
  rows_fn = per_node && !interpolated ? per_node_link_rows_fn() : pick_isa(&apply_rows_v4, &apply_rows_v3, &apply_rows_v2);
  for (int a = 0; a < 3; ++a) {
    c.per[a] = g.periodic[a];
    c.Ln[a] = g.n(a);
    c.hL[a] = 0.5 * g.n(a);
  }
  nt = nthreads < 1 ? 1 : nthreads;
  const std::size_t nacc = std::size_t(nt) * (kAcc * ns + 8);
  work_.resize(nacc + 10 * ns + 8);
  work = work_.data();  // 64-byte aligned (each thread's block is a multiple of 8 doubles): sum_links_v4
  const std::size_t mis = (reinterpret_cast<std::uintptr_t>(work) / sizeof(double)) % 8;
  if (mis) work += 8 - mis;
  std::fill(work, work + nacc, 0.0);
  double* so = work + nacc;  // sphere data in SoA, lattice units (v = w = 0 for fixed spheres)
  const double** dst[10] = {&c.soa.x, &c.soa.y, &c.soa.z, &c.soa.r2, &c.soa.vx, &c.soa.vy, &c.soa.vz, &c.soa.wx, &c.soa.wy, &c.soa.wz};
  for (int m = 0; m < 10; ++m) *dst[m] = so + m * ns;
  c.soa.shift = bfl_shift;
  for (std::size_t s = 0; s < ns; ++s) {
    const Sphere& S = spheres[s];
    const double z = S.fixed ? 0.0 : 1.0;
    so[s] = S.x[0];
    so[ns + s] = S.x[1];
    so[2 * ns + s] = S.x[2];
    so[3 * ns + s] = S.r * S.r;
    for (int a = 0; a < 3; ++a) {
      so[(4 + a) * ns + s] = z * S.v[a];
      so[(7 + a) * ns + s] = z * S.w[a];
    }
  }
}

void SphereLinkRows::rows(int k, int j0, int j1, int tid) const {
  if (!active) return;
  double* acc = work + std::size_t(tid) * (kAcc * ns + 8);
  const double t0 = omp_get_wtime();
  rows_fn(c, k, j0, j1, acc);
  acc[kAcc * ns] += omp_get_wtime() - t0;  // this thread's time in the links
}

double SphereLinkRows::seconds() const {
  if (!active) return 0.0;
  double t = 0.0;
  for (int i = 0; i < nt; ++i) t += work[std::size_t(i) * (kAcc * ns + 8) + kAcc * ns];
  return t / nt;
}

void SphereLinkRows::rows_hook(const void* self, int k, int j0, int j1, int tid) {
  static_cast<const SphereLinkRows*>(self)->rows(k, j0, j1, tid);
}

void SphereLinkRows::finish(std::vector<double>& F, std::vector<double>& T, BflMassBalance* bfl,
                            double* bc_seconds) const {
  F.assign(3 * ns, 0.0);
  T.assign(3 * ns, 0.0);
  if (bfl) {
    bfl->excess.assign(ns, 0.0);
    bfl->links.assign(ns, 0.0);
  }
  double tsum = 0.0;
  for (int t = 0; t < nt; ++t) {
    const double* acc = work + std::size_t(t) * (kAcc * ns + 8);
    for (std::size_t s = 0; s < ns; ++s) {
      for (int a = 0; a < 3; ++a) {
        F[3 * s + a] += acc[kAcc * s + a];
        T[3 * s + a] += acc[kAcc * s + 3 + a];
      }
      if (bfl) {
        bfl->excess[s] += acc[kAcc * s + 6];
        bfl->links[s] += acc[kAcc * s + 7];
      }
    }
    tsum += acc[kAcc * ns];
  }
  if (bc_seconds) *bc_seconds = tsum / nt;
}

void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, BflMassBalance& bfl, std::vector<double>& work, SphereLinkRows& R,
                        const std::vector<std::uint8_t>& in_sweep, bool per_node) {
  const Geometry& g = L.g;
  const int nt = omp_get_max_threads();
  if (interpolated) {
    bfl.resize(spheres.size());
    bfl.before_links();
  }
  R.setup(L, spheres, mask, interpolated, interpolated ? bfl.shift.data() : nullptr, work, nt, per_node);
  if (!R.active) return;
  // the layers the kernel's sweep does not take, in a fixed order (static schedule: the same
  // layers go to the same threads every step)
  std::vector<int>& todo = layer_scratch().todo;
  todo.clear();
  for (int k = 0; k < g.nz; ++k)
    if (!(std::size_t(k) < in_sweep.size() && in_sweep[k])) todo.push_back(k);
  const int nl = int(todo.size());
#pragma omp parallel for schedule(static) num_threads(nt) if (g.interior() >= 32768)
  for (int t = 0; t < nl; ++t) R.rows(todo[t], 0, g.ny, omp_get_thread_num());
}

void finish_sphere_links(const SphereLinkRows& R, bool interpolated, BflMassBalance& bfl, std::vector<double>& F,
                         std::vector<double>& T, double* link_seconds) {
  R.finish(F, T, interpolated && R.active ? &bfl : nullptr, link_seconds);
  if (interpolated && R.active) bfl.after_links();
}

}  // namespace lbm
