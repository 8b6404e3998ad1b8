// Solid/fluid flagging of spheres with periodic images. Work is limited to the bounding
// boxes of the spheres (old and new positions), never the whole lattice.
#pragma once
#include <cstdint>
#include <vector>

#include "lbm/lattice.hpp"
#include "lbm/particles.hpp"

namespace lbm {

struct ClearedNode {
  std::size_t node;  // padded index
  std::int32_t owner;
};

// Iterates the (wrapped) interior nodes of the bounding box of sphere s enlarged by pad,
// calling fn(node_index, i, j, k, d) with d the minimum-image vector node - centre.
// Along a periodic axis shorter than the box, each node is visited once.
template <class Fn>
inline void for_sphere_box(const Geometry& g, const Sphere& s, double pad, Fn&& fn) {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const int n = g.n(a);
    lo[a] = int(std::floor(s.x[a] - s.r - pad - 0.5));
    hi[a] = int(std::ceil(s.x[a] + s.r + pad - 0.5));
    if (g.periodic[a]) {
      if (hi[a] - lo[a] + 1 >= n) {
        lo[a] = 0;
        hi[a] = n - 1;
      }
    } else {
      if (lo[a] < 0) lo[a] = 0;
      if (hi[a] > n - 1) hi[a] = n - 1;
    }
  }
  for (int K = lo[2]; K <= hi[2]; ++K) {
    int k = K;
    if (!g.wrap(2, k)) continue;
    double dz = (k + 0.5) - s.x[2];
    if (g.periodic[2]) dz -= g.nz * std::nearbyint(dz / g.nz);
    for (int J = lo[1]; J <= hi[1]; ++J) {
      int j = J;
      if (!g.wrap(1, j)) continue;
      double dy = (j + 0.5) - s.x[1];
      if (g.periodic[1]) dy -= g.ny * std::nearbyint(dy / g.ny);
      for (int I = lo[0]; I <= hi[0]; ++I) {
        int i = I;
        if (!g.wrap(0, i)) continue;
        double dx = (i + 0.5) - s.x[0];
        if (g.periodic[0]) dx -= g.nx * std::nearbyint(dx / g.nx);
        const double d[3] = {dx, dy, dz};
        fn(g.idx(i, j, k), i, j, k, d);
      }
    }
  }
}

// Calls fn(node_index, i, j, k, d) for every interior node whose centre lies strictly inside
// the sphere (centre c, radius r): |node - c|^2 < r^2 with d the image-consistent vector
// node - c. Rows are clipped analytically, so no per-node wrapping of the distance.
template <class Fn>
inline void for_sphere_rows(const Geometry& g, const double c[3], double r, Fn&& fn) {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const int n = g.n(a);
    lo[a] = int(std::floor(c[a] - r - 0.5));
    hi[a] = int(std::ceil(c[a] + r - 0.5));
    if (g.periodic[a]) {
      if (hi[a] - lo[a] + 1 > n) {  // never visit a node twice: centre the window on c
        lo[a] = int(std::floor(c[a] - 0.5 * n));
        hi[a] = lo[a] + n - 1;
      }
    } else {
      if (lo[a] < 0) lo[a] = 0;
      if (hi[a] > n - 1) hi[a] = n - 1;
    }
  }
  const double r2 = r * r;
  for (int K = lo[2]; K <= hi[2]; ++K) {
    const double dz = (K + 0.5) - c[2];
    const double rz = r2 - dz * dz;
    if (rz <= 0) continue;
    const int k = K < 0 ? K + g.nz : (K >= g.nz ? K - g.nz : K);
    for (int J = lo[1]; J <= hi[1]; ++J) {
      const double dy = (J + 0.5) - c[1];
      const double ry = rz - dy * dy;
      if (ry <= 0) continue;
      const int j = J < 0 ? J + g.ny : (J >= g.ny ? J - g.ny : J);
      const double h = std::sqrt(ry);
      int ilo = int(std::floor(c[0] - h - 0.5)), ihi = int(std::ceil(c[0] + h - 0.5));
      if (ilo < lo[0]) ilo = lo[0];
      if (ihi > hi[0]) ihi = hi[0];
      const double dyz2 = dy * dy + dz * dz;
      for (int I = ilo; I <= ihi; ++I) {
        const double dx = (I + 0.5) - c[0];
        if (dx * dx + dyz2 >= r2) continue;
        const int i = I < 0 ? I + g.nx : (I >= g.nx ? I - g.nx : I);
        const double d[3] = {dx, dy, dz};
        fn(g.idx(i, j, k), i, j, k, d);
      }
    }
  }
}

// ---- chord form of the membership test of for_sphere_rows (bitwise the same test):
// the window lo..hi per axis (unwrapped, centred on c when a periodic axis is shorter than
// the sphere's box), and per row (J,K) of the window the contiguous I range [a,b] of nodes
// strictly inside (|node - c|^2 < r^2, the expression of for_sphere_rows).
struct SphereWindow {
  int lo[3], hi[3];
  bool centred = false;  // a periodic axis is shorter than the box (window = one period around c)
};
inline SphereWindow sphere_window(const Geometry& g, const double c[3], double r) {
  SphereWindow W;
  for (int a = 0; a < 3; ++a) {
    const int n = g.n(a);
    W.lo[a] = int(std::floor(c[a] - r - 0.5));
    W.hi[a] = int(std::ceil(c[a] + r - 0.5));
    if (g.periodic[a]) {
      if (W.hi[a] - W.lo[a] + 1 > n) {
        W.lo[a] = int(std::floor(c[a] - 0.5 * n));
        W.hi[a] = W.lo[a] + n - 1;
        W.centred = true;
      }
    } else {
      if (W.lo[a] < 0) W.lo[a] = 0;
      if (W.hi[a] > n - 1) W.hi[a] = n - 1;
    }
  }
  return W;
}
// Row (J,K), unwrapped in the window W of the sphere (c, r): returns false if no node of the
// row is inside, else the I range [a, b] (unwrapped).
inline bool row_chord(const SphereWindow& W, const double c[3], double r, int J, int K, int& a, int& b) {
  if (K < W.lo[2] || K > W.hi[2] || J < W.lo[1] || J > W.hi[1]) return false;
  const double r2 = r * r;
  const double dz = (K + 0.5) - c[2];
  const double rz = r2 - dz * dz;
  if (rz <= 0) return false;
  const double dy = (J + 0.5) - c[1];
  const double ry = rz - dy * dy;
  if (ry <= 0) return false;
  const double h = std::sqrt(ry);
  int ilo = int(std::floor(c[0] - h - 0.5)), ihi = int(std::ceil(c[0] + h - 0.5));
  if (ilo < W.lo[0]) ilo = W.lo[0];
  if (ihi > W.hi[0]) ihi = W.hi[0];
  const double dyz2 = dy * dy + dz * dz;
  // the inside set is an interval (the test is monotone in |I + 1/2 - c_x|): trim both ends
  while (ilo <= ihi) {
    const double dx = (ilo + 0.5) - c[0];
    if (dx * dx + dyz2 < r2) break;
    ++ilo;
  }
  while (ihi >= ilo) {
    const double dx = (ihi + 0.5) - c[0];
    if (dx * dx + dyz2 < r2) break;
    --ihi;
  }
  a = ilo;
  b = ihi;
  return ilo <= ihi;
}
inline int wrap_index(int V, int n) { return V < 0 ? V + n : (V >= n ? V - n : V); }
// Unwrapped image of the interior coordinate v in [lo, hi] along an axis; false if none.
inline bool window_image(const Geometry& g, int axis, int lo, int hi, int v, int& V) {
  if (g.periodic[axis]) {
    const int n = g.n(axis);
    int t = (v - lo) % n;
    if (t < 0) t += n;
    V = lo + t;
  } else {
    V = v;
  }
  return V >= lo && V <= hi;
}
// Whether the interior node (i,j,k) lies strictly inside sphere s (same test as the flagging).
inline bool node_inside(const Geometry& g, const Sphere& s, int i, int j, int k) {
  const SphereWindow W = sphere_window(g, s.x, s.r);
  int I, J, K, a, b;
  if (!window_image(g, 2, W.lo[2], W.hi[2], k, K) || !window_image(g, 1, W.lo[1], W.hi[1], j, J) ||
      !window_image(g, 0, W.lo[0], W.hi[0], i, I))
    return false;
  if (!row_chord(W, s.x, s.r, J, K, a, b)) return false;
  return I >= a && I <= b;
}

// Owner values of the ghost layers: periodic images of the interior, or kWallOwner.
constexpr std::int32_t kWallOwner = -3;
constexpr std::int32_t kReleased = -4;  // transient (incremental flagging): released, owner pending
void sync_owner_ghosts(Lattice& L);

// Owner field update from the spheres as flagged (old) to the new spheres: every interior
// node strictly inside a sphere is owned by the lowest index of the spheres containing it.
// `uncovered` receives the nodes that were solid and are fluid now (with their old owner),
// `covered` the nodes that were fluid and are solid now. The fluid mask follows the owner.
// Incremental (only the rows where a moved sphere's chord changed) when old and new sets
// have the same size and no window wraps a whole period; otherwise a full re-flag.
// Ghost owners are NOT synced here (call sync_owner_ghosts).
// Returns false when the full path was taken (callers rebuild derived data from scratch).
struct FlagScratch {  // reusable work space of update_flags (no per-step allocation)
  std::vector<std::vector<ClearedNode>> released;  // per thread
  std::vector<std::vector<std::size_t>> covered;    // per thread
  std::vector<ClearedNode> rel_all;
  std::vector<int> moved;
  std::vector<int> cell_start, cell_items;
};
// margin (optional, resized to new_s.size()): footprint_margin of every sphere flagged (each moved
// sphere on the incremental path, computed on its row walk at no extra root; all on the full path).
bool update_flags(Lattice& L, const SphereSet& old_s, const SphereSet& new_s, std::vector<ClearedNode>& uncovered,
                  std::vector<std::size_t>& covered, FlagScratch& work, std::vector<double>* margin = nullptr);

// Footprint margin of sphere s (lattice units): a lower bound of the distance its centre may move,
// radius unchanged, before any interior node crosses its surface, i.e. before its footprint
// (the nodes strictly inside, the test of for_sphere_rows) changes. A node at distance D from
// the centre stays on its side while the centre moves by less than |D - r| (triangle
// inequality), so the margin is the least |D - r| over the nodes; per row (J,K) of the sphere's
// window only the ends of the row's chord and their outer neighbours (or, without a chord, the
// node nearest to the centre) can be the nearest (D is monotone on either side of the centre),
// and nodes outside the window are >= 1 away. Cheap bound without a root per node:
// |D - r| >= min(1, |D^2 - r^2| / (2r + 1)) (D <= r + 1; beyond, |D - r| >= 1); less 1e-9 (1 + r) so that the floating-point
// membership test cannot flip either. 0 where the window comes within 2 nodes of a whole
// period (the flagging's full path). The caller skips the flagging of a sphere that moved by
// less than its margin since the owner field was computed: a step in which no footprint
// changes does no flagging work.
double footprint_margin(const Geometry& g, const Sphere& s);

}  // namespace lbm
