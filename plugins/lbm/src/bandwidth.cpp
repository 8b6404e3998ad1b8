#include "lbm/bandwidth.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

#include "lbm/d3q19.hpp"
#include "lbm/lattice.hpp"

namespace lbm {

namespace {
// one sweep in the kernel's order: blocks of 64 nodes (a lattice row), all 19 arrays read and
// written per node, i.e. 38 concurrent streams, as the pull kernel does
void sweep_kernel_order(const double* __restrict__ src, double* __restrict__ dst, std::size_t n, double a,
                        int threads) {
  constexpr int Q = d3q19::Q;
  constexpr std::size_t B = 64;
  const long nb = long((n + B - 1) / B);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long b = 0; b < nb; ++b) {
    const std::size_t lo = std::size_t(b) * B, len = std::min(n, lo + B) - lo;
    const double* s[Q];
    double* d[Q];
    for (int q = 0; q < Q; ++q) {
      s[q] = src + std::size_t(q) * n + lo;
      d[q] = dst + std::size_t(q) * n + lo;
    }
#pragma omp simd
    for (std::size_t i = 0; i < len; ++i) {
      d3q19::static_for<Q>([&](auto Qc) {
        constexpr int q = decltype(Qc)::value;
        d[q][i] = a * s[q][i];
      });
    }
  }
}

// one sweep: dst_q[n] = a * src_q[n] for all q, n (a = 1 at run time, so the compiler can
// neither drop the loads nor turn the loop into memcpy, which may use non-temporal stores)
void sweep(const double* __restrict__ src, double* __restrict__ dst, std::size_t n, double a, int threads) {
  constexpr int Q = d3q19::Q;
  const long nb = long((n + 1023) / 1024);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long b = 0; b < nb; ++b) {
    const std::size_t lo = std::size_t(b) * 1024, hi = std::min(n, lo + 1024);
    for (int q = 0; q < Q; ++q) {
      const double* __restrict__ s = src + std::size_t(q) * n;
      double* __restrict__ d = dst + std::size_t(q) * n;
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) d[i] = a * s[i];
    }
  }
}
// in place, kernel order: all 19 arrays per node read and rewritten
void sweep_inplace(double* f, std::size_t n, double a, int threads) {
  constexpr int Q = d3q19::Q;
  constexpr std::size_t B = 64;
  const long nb = long((n + B - 1) / B);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long b = 0; b < nb; ++b) {
    const std::size_t lo = std::size_t(b) * B, len = std::min(n, lo + B) - lo;
    double* d[Q];
    for (int q = 0; q < Q; ++q) d[q] = f + std::size_t(q) * n + lo;
#pragma omp simd
    for (std::size_t i = 0; i < len; ++i) {
      d3q19::static_for<Q>([&](auto Qc) {
        constexpr int q = decltype(Qc)::value;
        d[q][i] = a * d[q][i];
      });
    }
  }
}

double median_of(std::vector<double> ts) {
  std::sort(ts.begin(), ts.end());
  return ts.size() % 2 ? ts[ts.size() / 2] : 0.5 * (ts[ts.size() / 2 - 1] + ts[ts.size() / 2]);
}
}  // namespace

BandwidthResult bandwidth_test_inplace(std::size_t n_nodes, int threads, int repeats) {
  constexpr int Q = d3q19::Q;
  if (threads <= 0) threads = omp_get_max_threads();
  if (repeats < 1) repeats = 1;
  if (n_nodes < 1024) n_nodes = 1024;
  AlignedAllocator<double> al;
  double* f = al.allocate(Q * n_nodes);
  const long nb = long((n_nodes + 63) / 64);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long b = 0; b < nb; ++b) {  // first touch with the timed loop's schedule
    const std::size_t lo = std::size_t(b) * 64, hi = std::min(n_nodes, lo + 64);
    for (int q = 0; q < Q; ++q)
      for (std::size_t i = lo; i < hi; ++i) f[std::size_t(q) * n_nodes + i] = d3q19::w[q];
  }
  volatile double one = 1.0;
  sweep_inplace(f, n_nodes, one, threads);  // warm-up
  std::vector<double> ts;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = omp_get_wtime();
    sweep_inplace(f, n_nodes, one, threads);
    ts.push_back(omp_get_wtime() - t0);
  }
  al.deallocate(f, 0);
  const double tmed = median_of(ts);
  BandwidthResult R;
  R.threads = threads;
  R.gbps_median = kBytesPerNodeInPlace * double(n_nodes) / tmed / 1e9;
  R.gbps_best = kBytesPerNodeInPlace * double(n_nodes) / *std::min_element(ts.begin(), ts.end()) / 1e9;
  R.mnodes_median = double(n_nodes) / tmed / 1e6;
  return R;
}

BandwidthResult bandwidth_test(std::size_t n_nodes, int threads, int repeats, bool kernel_order) {
  constexpr int Q = d3q19::Q;
  if (threads <= 0) threads = omp_get_max_threads();
  if (repeats < 1) repeats = 1;
  if (n_nodes < 1024) n_nodes = 1024;
  AlignedAllocator<double> al;
  double* src = al.allocate(Q * n_nodes);
  double* dst = al.allocate(Q * n_nodes);
  // first touch with the same schedule as the timed sweeps
  const long nb = long((n_nodes + 1023) / 1024);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long b = 0; b < nb; ++b) {
    const std::size_t lo = std::size_t(b) * 1024, hi = std::min(n_nodes, lo + 1024);
    for (int q = 0; q < Q; ++q)
      for (std::size_t i = lo; i < hi; ++i) {
        src[std::size_t(q) * n_nodes + i] = d3q19::w[q];
        dst[std::size_t(q) * n_nodes + i] = 0.0;
      }
  }
  volatile double one = 1.0;
  auto run = [&](const double* a, double* b) {
    if (kernel_order)
      sweep_kernel_order(a, b, n_nodes, one, threads);
    else
      sweep(a, b, n_nodes, one, threads);
  };
  run(src, dst);  // warm-up
  std::vector<double> ts;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = omp_get_wtime();
    run(src, dst);
    ts.push_back(omp_get_wtime() - t0);
    std::swap(src, dst);
  }
  al.deallocate(src, 0);
  al.deallocate(dst, 0);
  std::sort(ts.begin(), ts.end());
  const double tmed = ts.size() % 2 ? ts[ts.size() / 2] : 0.5 * (ts[ts.size() / 2 - 1] + ts[ts.size() / 2]);
  BandwidthResult R;
  R.threads = threads;
  R.gbps_median = kBytesPerNodeUpdate * double(n_nodes) / tmed / 1e9;
  R.gbps_best = kBytesPerNodeUpdate * double(n_nodes) / ts.front() / 1e9;
  R.mnodes_median = double(n_nodes) / tmed / 1e6;
  return R;
}

}  // namespace lbm
