// Memory-bandwidth test shaped like the bulk kernel (for the roofline in bench/bench_lbm.py):
// two SoA blocks of 19 arrays of n_nodes doubles (the size of the two lattice grids),
// first-touched by the same static OpenMP schedule as the timed loop; each repeat reads the
// 19 source arrays and writes the 19 destination arrays (one node = 19 loads + 19 stores).
// Traffic counted per node: 19*8 read + 19*8 written + 19*8 write-allocate = 456 bytes.
#pragma once
#include <cstddef>

namespace lbm {

struct BandwidthResult {
  double gbps_median = 0.0;  // GB/s (1e9 B/s) counting 456 B per node, median over repeats
  double gbps_best = 0.0;    // best repeat
  double mnodes_median = 0.0;  // node rate of the copy = roofline MLUPS (median)
  int threads = 0;           // OpenMP threads used
};

// threads <= 0: the OpenMP default. repeats >= 1 timed sweeps (after one warm-up sweep).
// kernel_order: per node all 19 arrays (38 concurrent streams, the pull kernel's order);
// else array by array in blocks of 1024 nodes (2 streams at a time: plain streaming copy).
BandwidthResult bandwidth_test(std::size_t n_nodes, int threads, int repeats, bool kernel_order = true);

constexpr double kBytesPerNodeUpdate = 456.0;  // 19 x 8 x (read + write + write-allocate)

// In-place variant shaped like the AA kernel: ONE SoA block of 19 arrays, each repeat reads
// and rewrites all 19 arrays per node (38 streams on 19 arrays, no write-allocate: the lines
// are in cache when written). Counted per node: 19*8 read + 19*8 written = 304 bytes.
BandwidthResult bandwidth_test_inplace(std::size_t n_nodes, int threads, int repeats);
constexpr double kBytesPerNodeInPlace = 304.0;

}  // namespace lbm
