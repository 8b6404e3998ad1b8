// Floor of a sphere-link pass that walks a precomputed link list (docs/performance.md,
// session 10). The benchmark bed of bench_lbm.py (60 x 60 x 350 nodes + ghosts, 1000 spheres of
// radius 5 dx on a BCC lattice of cell 12 dx, jitter 0.15 dx, x/y periodic): the links are the
// pairs (fluid node x, direction q) with x + c_q inside a sphere, listed once before timing as
// (source slot, destination slot, sphere, constant). The timed pass does the least any link
// pass must do: per link one population read, one written (f[dst] = f[src] - a) and one force
// component summed per sphere. No geometry, no wall velocity, no interpolation, no listing.
//
//   containers/run bash -c "g++ -O3 -march=native -o build/link_floor bench/link_floor.cpp"
//   containers/run build/link_floor [repeats=20] [evict=1] [order=layer|node]
//
// evict=1: between passes every cache line of the populations is touched once (as the bulk
// kernel does between two link passes); that sweep is timed alone and subtracted.
// order=layer: links by (z layer, q, node) as sphere_boundary.cpp takes them; node: by node.
// Prints ns per link (best of the repeats), to compare with the per-link budget of issue 8.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 20;
  const bool evict = argc > 2 ? std::atoi(argv[2]) != 0 : true;
  const bool node_order = argc > 3 && std::strcmp(argv[3], "node") == 0;
  if (reps < 1) {
    std::fprintf(stderr, "link_floor: error: repeats = %d must be >= 1\n", reps);
    return 2;
  }
  const int nx = 60, ny = 60, nz = 350, px = nx + 2, py = ny + 2, pz = nz + 2;
  const long N = long(px) * py * pz;
  // D3Q19, opposite pairs (1,2), (3,4), ...
  const int cx[19] = {0, 1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0};
  const int cy[19] = {0, 0, 0, 1, -1, 0, 0, 1, -1, -1, 1, 0, 0, 0, 0, 1, -1, 1, -1};
  const int cz[19] = {0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 1, -1, -1, 1, 1, -1, -1, 1};
  auto idx = [&](int i, int j, int k) { return (long(k + 1) * py + (j + 1)) * px + (i + 1); };
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> jit(-0.15, 0.15);
  std::vector<double> sx, sy, sz;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        for (double off : {0.0, 0.5}) {
          sx.push_back((i + off + 0.25) * 12 + jit(rng));
          sy.push_back((j + off + 0.25) * 12 + jit(rng));
          sz.push_back((k + off + 0.3) * 12 + jit(rng));
        }
  const int ns = int(sx.size());
  std::vector<int> own(N, -1);
  for (int s = 0; s < ns; ++s)
    for (int k = std::max(0, int(sz[s] - 6)); k < std::min(nz, int(sz[s] + 6)); ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          double dx = i + 0.5 - sx[s], dy = j + 0.5 - sy[s];
          const double dz = k + 0.5 - sz[s];
          dx -= nx * std::nearbyint(dx / nx);
          dy -= ny * std::nearbyint(dy / ny);
          if (dx * dx + dy * dy + dz * dz < 25.0) own[idx(i, j, k)] = s;
        }
  std::vector<std::int32_t> src, dst, sid;
  std::vector<double> a;
  for (int k = 0; k < nz; ++k)
    for (int q = 1; q < 19; ++q)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const long x = idx(i, j, k);
          const int kk = k + cz[q];
          if (own[x] != -1 || kk < 0 || kk >= nz) continue;
          const int s = own[idx((i + cx[q] + nx) % nx, (j + cy[q] + ny) % ny, kk)];
          if (s < 0) continue;
          const int qb = q % 2 ? q + 1 : q - 1;
          src.push_back(std::int32_t(q * N + x));
          dst.push_back(std::int32_t(qb * N + x));
          sid.push_back(s);
          a.push_back(1e-3 * (q % 3));
        }
  const long nl = long(src.size());
  if (node_order) {
    std::vector<long> o(nl);
    std::iota(o.begin(), o.end(), 0L);
    std::stable_sort(o.begin(), o.end(), [&](long p, long r) { return dst[p] % N < dst[r] % N; });
    auto S = src, D = dst, I = sid;
    auto A = a;
    for (long l = 0; l < nl; ++l) {
      src[l] = S[o[l]];
      dst[l] = D[o[l]];
      sid[l] = I[o[l]];
      a[l] = A[o[l]];
    }
  }
  std::vector<double> f(19 * N, 1.0 / 19), F(4 * ns, 0.0);
  auto sweep = [&] {
    for (long n = 0; n < 19 * N; n += 8) f[n] += 1e-12;
  };
  using clk = std::chrono::steady_clock;
  double best = 1e30, best_sweep = 1e30;
  for (int r = 0; r < reps; ++r) {
    if (evict) {
      const auto s0 = clk::now();
      sweep();
      best_sweep = std::min(best_sweep, std::chrono::duration<double>(clk::now() - s0).count());
    }
    const auto t0 = clk::now();
    for (long l = 0; l < nl; ++l) {
      const double fo = f[src[l]];
      const double fi = fo - a[l];
      f[dst[l]] = fi;
      F[4 * sid[l]] += fo + fi;
    }
    best = std::min(best, std::chrono::duration<double>(clk::now() - t0).count());
  }
  std::printf("link_floor: %ld links (%.2f per node), order %s, evict %d: pass %.2f ms = %.2f ns per link"
              " (best of %d%s)  [check %g]\n",
              nl, double(nl) / (long(nx) * ny * nz), node_order ? "node" : "layer", int(evict), 1e3 * best,
              1e9 * best / nl, reps, evict ? "; the eviction sweep timed apart" : "", F[0]);
  return 0;
}
