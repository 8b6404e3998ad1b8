#include "lbm/particle_flagging.hpp"

#include <omp.h>

#include <algorithm>
#include <climits>
#include <cmath>

namespace lbm {

namespace {

// Atomic "lowest index wins" claim of node n by sphere s (negative owners count as free).
// Returns true if s became the owner; prev = the owner it replaced.
inline bool claim(std::int32_t* own, std::size_t n, std::int32_t s, std::int32_t& prev) {
  std::int32_t cur = __atomic_load_n(own + n, __ATOMIC_RELAXED);
  for (;;) {
    const std::int32_t eff = cur < 0 ? INT32_MAX : cur;
    if (s >= eff) return false;
    if (__atomic_compare_exchange_n(own + n, &cur, s, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
      prev = cur;
      return true;
    }
  }
}

// Calls fn(j, k, a, b, shift) for every row chord of sphere s (interior row (j,k), unwrapped I
// range [a, b]; interior i = wrap_index(I, nx)).
template <class Fn>
inline void for_chords(const Geometry& g, const Sphere& s, Fn&& fn) {
  const SphereWindow W = sphere_window(g, s.x, s.r);
  for (int K = W.lo[2]; K <= W.hi[2]; ++K)
    for (int J = W.lo[1]; J <= W.hi[1]; ++J) {
      int a, b;
      if (!row_chord(W, s.x, s.r, J, K, a, b)) continue;
      fn(wrap_index(J, g.ny), wrap_index(K, g.nz), a, b);
    }
}

// Least |D^2 - r^2| over the nodes of row (J,K) that can be nearest to the surface of the
// sphere (c, r) (footprint_margin): the ends a, b of the row's chord and their outer neighbours
// (has), or the node nearest to the centre (no node of the row inside); clamped to the window.
inline double row_margin2(const SphereWindow& W, const double c[3], double r, int J, int K, bool has, int a, int b) {
  if (K < W.lo[2] || K > W.hi[2] || J < W.lo[1] || J > W.hi[1]) return 1e300;  // >= 1 away
  const double dz = (K + 0.5) - c[2], dy = (J + 0.5) - c[1];
  const double dyz2 = dy * dy + dz * dz, r2 = r * r;  // as in row_chord
  int cand[4];
  if (has) {
    cand[0] = a - 1, cand[1] = a, cand[2] = b, cand[3] = b + 1;
  } else {
    const int i0 = int(std::floor(c[0] - 0.5));
    cand[0] = cand[1] = i0, cand[2] = cand[3] = i0 + 1;
  }
  double m = 1e300;
  for (int I : cand) {
    const int Ic = std::min(std::max(I, W.lo[0]), W.hi[0]);
    const double dx = (Ic + 0.5) - c[0];
    m = std::min(m, std::fabs(dx * dx + dyz2 - r2));
  }
  return m;
}
// The margin from the least |D^2 - r^2| (footprint_margin): |D - r| >= min(1, |D^2 - r^2| / (2r + 1)).
inline double margin_from(double m2, double r) {
  return std::max(0.0, std::min(1.0, m2 / (2.0 * r + 1.0)) - 1e-9 * (1.0 + r));
}
inline bool margin_possible(const Geometry& g, const SphereWindow& W) {
  if (W.centred) return false;
  for (int a = 0; a < 3; ++a)
    if (g.periodic[a] && W.hi[a] - W.lo[a] + 3 > g.n(a)) return false;
  return true;
}

struct MovedInfo {
  SphereWindow Wo, Wn;
  int m[3];          // old unwrapped coordinate = new unwrapped coordinate + m n
  int ulo[3], uhi[3];  // union of the windows in the new frame
};

// Row-wise difference of the old and new footprints of one moved sphere (new frame):
// rel(j, k, I0, I1) for each maximal run [I0, I1] of (old \\ new), add(...) for (new \\ old).
// m2: least |D^2 - r^2| of the new footprint's rows (row_margin2), lowered.
template <class FR, class FA>
inline void for_diff_runs(const Geometry& g, const Sphere& so, const Sphere& sn, const MovedInfo& M, FR&& rel, FA&& add,
                          double& m2) {
  auto diff = [](int pa, int pb, bool hm, int ma, int mb, int j, int k, auto&& fn) {
    if (!hm || mb < pa || ma > pb) {
      fn(j, k, pa, pb);
      return;
    }
    if (pa < ma) fn(j, k, pa, ma - 1);
    if (pb > mb) fn(j, k, mb + 1, pb);
  };
  for (int K = M.ulo[2]; K <= M.uhi[2]; ++K)
    for (int J = M.ulo[1]; J <= M.uhi[1]; ++J) {
      int a0 = 0, b0 = -1, a1 = 0, b1 = -1;
      const bool h0 = row_chord(M.Wo, so.x, so.r, J + M.m[1] * g.ny, K + M.m[2] * g.nz, a0, b0);
      const bool h1 = row_chord(M.Wn, sn.x, sn.r, J, K, a1, b1);
      m2 = std::min(m2, row_margin2(M.Wn, sn.x, sn.r, J, K, h1, a1, b1));
      if (!h0 && !h1) continue;
      if (h0) {
        a0 -= M.m[0] * g.nx;
        b0 -= M.m[0] * g.nx;
      }
      if (h0 && h1 && a0 == a1 && b0 == b1) continue;
      const int j = wrap_index(J, g.ny), k = wrap_index(K, g.nz);
      if (h0) diff(a0, b0, h1, a1, b1, j, k, rel);
      if (h1) diff(a1, b1, h0, a0, b0, j, k, add);
    }
}

struct Run {
  int j, k, I0, I1, s;
};

}  // namespace

bool update_flags(Lattice& L, const SphereSet& old_s, const SphereSet& new_s, std::vector<ClearedNode>& uncovered,
                  std::vector<std::size_t>& covered, FlagScratch& work, std::vector<double>* margin) {
  if (margin) margin->resize(new_s.size());
  const Geometry& g = L.g;
  std::int32_t* own = L.owner.data();
  std::uint8_t* fl = L.fluid.data();
  uncovered.clear();
  covered.clear();
  const int nt = omp_get_max_threads();
  work.released.resize(nt);
  work.covered.resize(nt);
  for (auto& v : work.released) v.clear();
  for (auto& v : work.covered) v.clear();
  const long ns_new = long(new_s.size());
  const bool par = ns_new >= 16;

  // ---------------------------------------------------------------- incremental path?
  bool incremental = old_s.size() == new_s.size();
  std::vector<int>& moved = work.moved;
  moved.clear();
  std::vector<MovedInfo> info;
  if (incremental) {
    for (std::size_t s = 0; s < new_s.size(); ++s)
      if (!new_s[s].same_shape(old_s[s])) moved.push_back(int(s));
    info.resize(moved.size());
    for (std::size_t t = 0; incremental && t < moved.size(); ++t) {
      const Sphere &so = old_s[moved[t]], &sn = new_s[moved[t]];
      MovedInfo& M = info[t];
      M.Wo = sphere_window(g, so.x, so.r);
      M.Wn = sphere_window(g, sn.x, sn.r);
      if (M.Wo.centred || M.Wn.centred) incremental = false;
      for (int a = 0; a < 3; ++a) {
        const int n = g.n(a);
        M.m[a] = g.periodic[a] ? int(std::nearbyint((so.x[a] - sn.x[a]) / n)) : 0;
        M.ulo[a] = std::min(M.Wn.lo[a], M.Wo.lo[a] - M.m[a] * n);
        M.uhi[a] = std::max(M.Wn.hi[a], M.Wo.hi[a] - M.m[a] * n);
        if (g.periodic[a] && M.uhi[a] - M.ulo[a] + 1 > n) incremental = false;
      }
    }
  }

  if (!incremental) {
    // ---------------------------------------------------------------- full re-flag
    std::vector<ClearedNode>& cleared = work.rel_all;
    cleared.clear();
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        const std::size_t base = g.idx(0, j, k);
        for (int i = 0; i < g.nx; ++i)
          if (own[base + i] >= 0) {
            cleared.push_back(ClearedNode{base + i, own[base + i]});
            own[base + i] = -1;
          }
      }
#pragma omp parallel for schedule(dynamic, 4) if (par)
    for (long s = 0; s < ns_new; ++s)
      for_chords(g, new_s[s], [&](int j, int k, int a, int b) {
        for (int I = a; I <= b; ++I) {
          std::int32_t prev;
          claim(own, g.idx(wrap_index(I, g.nx), j, k), std::int32_t(s), prev);
        }
      });
#pragma omp parallel for schedule(static) if (g.interior() >= 32768)
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        const std::size_t base = g.idx(0, j, k);
        for (int i = 0; i < g.nx; ++i) fl[base + i] = own[base + i] == -1 ? 1 : 0;
      }
    for (const ClearedNode& c : cleared)
      if (own[c.node] == -1) uncovered.push_back(c);
    if (margin) {
#pragma omp parallel for schedule(static) if (par)
      for (long s = 0; s < ns_new; ++s) (*margin)[s] = footprint_margin(g, new_s[s]);
    }
    return false;
  }

  const long nm = long(moved.size());
  const bool parm = nm >= 16;
  // ---- phase 1: each moved sphere releases the nodes of (old \ new) it owns and records
  // the runs of (new \ old); phase 2 (after a barrier): it claims those (lowest index wins)
  static thread_local std::vector<Run> runs;
#pragma omp parallel if (parm)
  {
    const int tid = omp_get_thread_num();
    std::vector<ClearedNode>& rel = work.released[tid];
    std::vector<std::size_t>& cov = work.covered[tid];
    runs.clear();
#pragma omp for schedule(dynamic, 4)
    for (long t = 0; t < nm; ++t) {
      const int s = moved[t];
      double m2 = 1e300;
      for_diff_runs(
          g, old_s[s], new_s[s], info[t],
          [&](int j, int k, int I0, int I1) {
            for (int I = I0; I <= I1; ++I) {
              const std::size_t n = g.idx(wrap_index(I, g.nx), j, k);
              if (own[n] == s) {
                own[n] = kReleased;
                rel.push_back(ClearedNode{n, s});
              }
            }
          },
          [&](int j, int k, int I0, int I1) { runs.push_back(Run{j, k, I0, I1, s}); }, m2);
      if (margin) (*margin)[s] = margin_possible(g, info[t].Wn) ? margin_from(m2, new_s[s].r) : 0.0;
    }  // implicit barrier: all releases done
    for (const Run& R : runs)
      for (int I = R.I0; I <= R.I1; ++I) {
        const std::size_t n = g.idx(wrap_index(I, g.nx), R.j, R.k);
        std::int32_t prev;
        if (claim(own, n, R.s, prev) && prev == -1) {
          fl[n] = 0;  // the only claim that found the node fluid
          cov.push_back(n);
        }
      }
  }
  std::vector<ClearedNode>& rel_all = work.rel_all;
  rel_all.clear();
  for (int t = 0; t < nt; ++t) {
    rel_all.insert(rel_all.end(), work.released[t].begin(), work.released[t].end());
    covered.insert(covered.end(), work.covered[t].begin(), work.covered[t].end());
  }
  if (rel_all.empty()) return true;
  // ---- phase 3: a released node belongs to the lowest-index (new) sphere containing it.
  // Candidates from a cell grid of the new centres (cell width >= r_max + 1).
  double rmax = 0.0;
  for (const Sphere& s : new_s) rmax = std::max(rmax, s.r);
  int nc[3];
  for (int a = 0; a < 3; ++a) nc[a] = std::max(1, int(g.n(a) / (rmax + 1.0)));
  const int ncell = nc[0] * nc[1] * nc[2];
  auto cell_of = [&](int a, double x) {
    int c = int(std::floor(x * nc[a] / g.n(a)));
    return c < 0 ? 0 : (c >= nc[a] ? nc[a] - 1 : c);
  };
  std::vector<int>& cs = work.cell_start;
  std::vector<int>& ci = work.cell_items;
  cs.assign(ncell + 1, 0);
  ci.resize(new_s.size());
  auto cell_id = [&](const Sphere& s) {
    return cell_of(0, s.x[0]) + nc[0] * (cell_of(1, s.x[1]) + nc[1] * cell_of(2, s.x[2]));
  };
  for (const Sphere& s : new_s) ++cs[cell_id(s) + 1];
  for (int c = 0; c < ncell; ++c) cs[c + 1] += cs[c];
  {
    std::vector<int> fill(cs.begin(), cs.end() - 1);
    for (std::size_t s = 0; s < new_s.size(); ++s) ci[fill[cell_id(new_s[s])]++] = int(s);
  }
  const long nr = long(rel_all.size());
  const std::size_t PX = g.PX, PXY = std::size_t(g.PX) * g.PY;
  // the per-thread lists are reused for the uncovered nodes: all emptied here (a serial
  // region below uses only thread 0's; the others' releases must not be read as uncovered)
  for (auto& v : work.released) v.clear();
#pragma omp parallel if (nr >= 256)
  {
    std::vector<ClearedNode>& unc = work.released[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (long r = 0; r < nr; ++r) {
      const std::size_t n = rel_all[r].node;
      const int v[3] = {int(n % PX) - 1, int((n / PX) % g.PY) - 1, int(n / PXY) - 1};
      int clo[3], chi[3];
      for (int a = 0; a < 3; ++a) {
        const int c = cell_of(a, v[a] + 0.5);
        if (nc[a] < 3) {
          clo[a] = 0;
          chi[a] = nc[a] - 1;
        } else if (g.periodic[a]) {
          clo[a] = c - 1;
          chi[a] = c + 1;
        } else {
          clo[a] = std::max(0, c - 1);
          chi[a] = std::min(nc[a] - 1, c + 1);
        }
      }
      std::int32_t best = INT32_MAX;
      for (int cz = clo[2]; cz <= chi[2]; ++cz)
        for (int cy = clo[1]; cy <= chi[1]; ++cy)
          for (int cx = clo[0]; cx <= chi[0]; ++cx) {
            const int c = (cx + nc[0]) % nc[0] + nc[0] * ((cy + nc[1]) % nc[1] + nc[1] * ((cz + nc[2]) % nc[2]));
            for (int it = cs[c]; it < cs[c + 1]; ++it) {
              const int s = ci[it];
              if (s < best && node_inside(g, new_s[s], v[0], v[1], v[2])) best = s;
            }
          }
      if (best == INT32_MAX) {
        own[n] = -1;
        fl[n] = 1;
        unc.push_back(rel_all[r]);
      } else {
        own[n] = best;
      }
    }
  }
  for (int t = 0; t < nt; ++t) uncovered.insert(uncovered.end(), work.released[t].begin(), work.released[t].end());
  return true;
}

double footprint_margin(const Geometry& g, const Sphere& s) {
  const SphereWindow W = sphere_window(g, s.x, s.r);
  if (!margin_possible(g, W)) return 0.0;
  double m2 = 1e300;
  for (int K = W.lo[2]; K <= W.hi[2]; ++K)
    for (int J = W.lo[1]; J <= W.hi[1]; ++J) {
      int a = 0, b = -1;
      const bool has = row_chord(W, s.x, s.r, J, K, a, b);
      m2 = std::min(m2, row_margin2(W, s.x, s.r, J, K, has, a, b));
    }
  return margin_from(m2, s.r);
}

void sync_owner_ghosts(Lattice& L) {
  const Geometry& g = L.g;
  for (int a = 0; a < 3; ++a) {
    const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    const int n = g.n(a), n1 = g.n(t1), n2 = g.n(t2);
    for (int v2 = -1; v2 <= n2; ++v2)
      for (int v1 = -1; v1 <= n1; ++v1) {
        int lo[3], hi[3], slo[3], shi[3];
        lo[t1] = hi[t1] = slo[t1] = shi[t1] = v1;
        lo[t2] = hi[t2] = slo[t2] = shi[t2] = v2;
        lo[a] = -1;
        hi[a] = n;
        slo[a] = n - 1;
        shi[a] = 0;
        const std::size_t dl = g.idx(lo[0], lo[1], lo[2]), dh = g.idx(hi[0], hi[1], hi[2]);
        if (g.periodic[a]) {
          L.owner[dl] = L.owner[g.idx(slo[0], slo[1], slo[2])];
          L.owner[dh] = L.owner[g.idx(shi[0], shi[1], shi[2])];
        } else {
          L.owner[dl] = kWallOwner;
          L.owner[dh] = kWallOwner;
        }
      }
  }
}

}  // namespace lbm
