#include "lbm/per_node_links.hpp"

#include <cstdint>
#include <utility>
#include <vector>

#include "lbm/d3q19.hpp"
#include "lbm/kernel_isa.hpp"

namespace lbm {

namespace {

// The link sums of one node and one sphere (per_node_links.hpp) in four 4-wide vectors, so that
// a link adds into them with five vector operations and they stay in registers:
// S = (S0, S1, S2, -), CD = (C0, C1, C2, D), Md = (Mxx, Myy, Mzz, -), Mo = (Mxy, Mxz, Myz, -).
typedef double v4d __attribute__((vector_size(32)));
struct NodeSums {
  v4d S = {0, 0, 0, 0}, CD = {0, 0, 0, 0}, Md = {0, 0, 0, 0}, Mo = {0, 0, 0, 0};
};
struct DirTab {  // per direction q: (cx, cy, cz, 1) and (cx cy, cx cz, cy cz, 0)
  v4d c[d3q19::Q], co[d3q19::Q];
  DirTab() {
    using namespace d3q19;
    for (int q = 0; q < Q; ++q) {
      c[q] = v4d{double(cx[q]), double(cy[q]), double(cz[q]), 1.0};
      co[q] = v4d{double(cx[q] * cy[q]), double(cx[q] * cz[q]), double(cy[q] * cz[q]), 0.0};
    }
  }
};
const DirTab& dir_tab() {
  static const DirTab t;
  return t;
}

// force and torque of one node's links to sphere s from its sums, added to acc
LBM_INLINE void flush(const NodeSums& a, const double d[3], const double u[3], const double W[3], double* A) {
  const double S0 = a.S[0], S1 = a.S[1], S2 = a.S[2];
  const double C0 = a.CD[0], C1 = a.CD[1], C2 = a.CD[2], D = a.CD[3];
  const double Mxx = a.Md[0], Myy = a.Md[1], Mzz = a.Md[2], Mxy = a.Mo[0], Mxz = a.Mo[1], Myz = a.Mo[2];
  const double F0 = S0 - D * u[0] - 0.5 * (W[1] * C2 - W[2] * C1);
  const double F1 = S1 - D * u[1] - 0.5 * (W[2] * C0 - W[0] * C2);
  const double F2 = S2 - D * u[2] - 0.5 * (W[0] * C1 - W[1] * C0);
  const double tr = Mxx + Myy + Mzz;
  const double MW0 = Mxx * W[0] + Mxy * W[1] + Mxz * W[2];
  const double MW1 = Mxy * W[0] + Myy * W[1] + Myz * W[2];
  const double MW2 = Mxz * W[0] + Myz * W[1] + Mzz * W[2];
  A[0] += F0;
  A[1] += F1;
  A[2] += F2;
  A[3] += d[1] * F2 - d[2] * F1 - 0.5 * (C1 * u[2] - C2 * u[1]) - 0.25 * (W[0] * tr - MW0);
  A[4] += d[2] * F0 - d[0] * F2 - 0.5 * (C2 * u[0] - C0 * u[2]) - 0.25 * (W[1] * tr - MW1);
  A[5] += d[0] * F1 - d[1] * F0 - 0.5 * (C0 * u[1] - C1 * u[0]) - 0.25 * (W[2] * tr - MW2);
}

// The fluid nodes with links of rows j0 .. j1 - 1 of a layer (branch-free compaction), and a
// prefetch of the slots their links read and write: f*_q(x) lies with the solid node (no
// kernel update brings it into the cache) and, in the streaming step, so does the pull slot.
// A row block is listed and prefetched one block ahead (the previous call of the same layer and
// thread), so that the lines arrive while the kernel updates the current block.
struct LinkNode {
  long x;           // padded index
  std::uint32_t m;  // link mask
  int i, j;
};
struct NodeList {
  std::vector<LinkNode> v;
  int n = 0, k = -1, j0 = -1;  // the rows listed: j0 .. of layer k of the populations f
  const pop_t* f = nullptr;
};
LBM_INLINE void list_rows(const SphereLinkRows::Ctx& c, int k, int j0, int j1, NodeList& L) {
  const Geometry& g = *c.g;
  const SphereLinkRows::Tab& T = c.tab;
  const std::size_t need = std::size_t(j1 - j0) * std::size_t(g.nx);
  if (L.v.size() < need) L.v.resize(need);
  int n = 0;
  for (int j = j0; j < j1; ++j) {
    const long base = long(g.idx(0, j, k));
    const std::uint32_t* mk = c.mk + base;
    for (int i = 0; i < g.nx; ++i) {
      const std::uint32_t m = mk[i];
      L.v[n] = LinkNode{base + i, m, i, j};
      n += m != 0u;
    }
  }
  for (int t = 0; t < n; ++t) {
    const long x = L.v[t].x;
    for (std::uint32_t m = L.v[t].m; m; m &= m - 1u) {
      const int q = __builtin_ctz(m);
      __builtin_prefetch(c.f + x + T.post[q], 0, 3);
      __builtin_prefetch(c.f + x + T.pullb[q], 1, 3);
    }
  }
  L.n = n;
  L.k = k;
  L.j0 = j0;
  L.f = c.f;
}
NodeList* node_lists() {  // per thread: the current block's list and the next one's
  static thread_local NodeList L[2];
  return L;
}

LBM_INLINE void rows_impl(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* __restrict__ acc) {
  constexpr int kA = SphereLinkRows::kAcc;
  using namespace d3q19;
  const Geometry& g = *c.g;
  NodeList* NL = node_lists();
  if (!(NL[1].k == k && NL[1].j0 == j0 && NL[1].f == c.f)) list_rows(c, k, j0, j1, NL[1]);  // not listed ahead
  std::swap(NL[0], NL[1]);  // NL[0]: these rows
  const int jn = j1 + (j1 - j0) < g.ny ? j1 + (j1 - j0) : g.ny;
  if (j1 < g.ny) list_rows(c, k, j1, jn, NL[1]);  // the next block, ahead
  else NL[1].k = -1;
  const NodeList& L = NL[0];
  pop_t* __restrict__ f = c.f;
  const std::int32_t* __restrict__ own = c.own;
  const SphereLinkRows::Tab& T = c.tab;
  const SphereLinkRows::SoA& S = c.soa;
  const DirTab& DT = dir_tab();
  const double inf = __builtin_inf();
  const double hw[3] = {c.per[0] ? c.hL[0] : inf, c.per[1] ? c.hL[1] : inf, c.per[2] ? c.hL[2] : inf};
  const double pz = k + 0.5;
  for (int t = 0; t < L.n; ++t) {
    const LinkNode& nd = L.v[t];
    std::uint32_t m = nd.m;
    const long x = nd.x;
    const int i = nd.i, j = nd.j;
    int cur = -1;
    double d[3] = {0, 0, 0}, u[3] = {0, 0, 0}, W[3] = {0, 0, 0};
    NodeSums a;
    do {
      const int q = __builtin_ctz(m);
      m &= m - 1u;
      const int s = own[x + T.off[q]];
      if (s != cur) {  // the first link of the node, or one to another sphere
        if (cur >= 0) flush(a, d, u, W, acc + kA * cur);
        cur = s;
        a = NodeSums{};
        const double p[3] = {i + 0.5, j + 0.5, pz}, X[3] = {S.x[s], S.y[s], S.z[s]};
        for (int ax = 0; ax < 3; ++ax) {  // node - centre, minimum image along periodic axes
          double v = p[ax] - X[ax];
          v += (v < -hw[ax] ? c.Ln[ax] : 0.0) - (v > hw[ax] ? c.Ln[ax] : 0.0);
          d[ax] = v;
        }
        W[0] = S.wx[s];
        W[1] = S.wy[s];
        W[2] = S.wz[s];
        u[0] = S.vx[s] + W[1] * d[2] - W[2] * d[1];
        u[1] = S.vy[s] + W[2] * d[0] - W[0] * d[2];
        u[2] = S.vz[s] + W[0] * d[1] - W[1] * d[0];
      }
      const double c0 = T.cx[q], c1 = T.cy[q], c2 = T.cz[q];
      const double fq = pop_get(f, x + T.post[q], q);  // f*_q(x)
      const double dl = T.w6[q] * (c0 * u[0] + c1 * u[1] + c2 * u[2]);  // f*_q - f_qbar
      const double fin = fq - dl;
      pop_set(f, x + T.pullb[q], opp[q], fin);  // the slot x pulls along qbar
      const double sm = fq + fin - T.w2[q];
      const v4d cq = DT.c[q], e = cq * dl;
      a.S += cq * sm;
      a.CD += e;
      a.Md += e * cq;
      a.Mo += DT.co[q] * dl;
    } while (m);
    flush(a, d, u, W, acc + kA * cur);
  }
}

__attribute__((target("arch=x86-64-v4"))) void rows_v4(const SphereLinkRows::Ctx& c, int k, int j0, int j1,
                                                        double* acc) {
  rows_impl(c, k, j0, j1, acc);  // 32 vector registers: the node sums and the sphere data stay in them
}
__attribute__((target("arch=x86-64-v3"))) void rows_v3(const SphereLinkRows::Ctx& c, int k, int j0, int j1,
                                                        double* acc) {
  rows_impl(c, k, j0, j1, acc);
}
void rows_v2(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* acc) { rows_impl(c, k, j0, j1, acc); }

}  // namespace

void (*per_node_link_rows_fn())(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* acc) {
  return pick_isa(&rows_v4, &rows_v3, &rows_v2);
}

}  // namespace lbm
