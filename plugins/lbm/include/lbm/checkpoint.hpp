// Binary checkpoint format of lbm::Fluid (little-endian, native doubles).
//   header: magic "LBMCKPT\0", u32 version, u32 header_bytes, i32 nx, ny, nz, i32 Q,
//           u64 payload_bytes, u64 payload_hash (FNV-1a on 64-bit words), then the
//           parameter block (doubles/ints that must match the loading Fluid)
//   payload: step count, max Mach seen, spheres, owner field, populations fA (padded grid),
//            last forces and torques; version 3 adds the AA layout flag (u8 swapped) at the
//            end of the small block; version 4 then the BFL mass balance (u64 n, n doubles
//            of debt, n doubles of last link counts: bfl_mass_balance.hpp).
// Version 2 files (two-grid pull scheme: f*_q(x) in slot q at x) are still read: they are
// converted to the swapped AA layout (slot qbar at x), which continues the run identically.
// Written to "<path>.tmp" then renamed over <path> (a killed run never leaves a file that
// looks complete). load() checks magic, version, sizes, parameters and hash before it
// touches the state of the Fluid.
#pragma once
#include <cstdint>

namespace lbm {
namespace checkpoint {
constexpr char kMagic[8] = {'L', 'B', 'M', 'C', 'K', 'P', 'T', '\0'};
constexpr std::uint32_t kVersion = 4;  // 2: published forces and previous-step sums; 3: AA layout; 4: BFL mass
constexpr std::uint32_t kOldestVersion = 2;  // oldest version load() reads
}  // namespace checkpoint
}  // namespace lbm
