// Instruction set of the bulk kernel, chosen at run time (once per process): the widest of
// x86-64-v4 (AVX-512, 8 doubles per vector), x86-64-v3 (AVX2 + FMA, 4) and x86-64-v2 (SSE4.2,
// 2; the library's baseline -march) that the CPU supports. The environment variable LBM_ISA
// (v2, v3, v4) caps the choice, e.g. to compare the paths or to run the validation suite on
// each; a value the CPU cannot run, or any other value, is an error at the first use.
#pragma once
#include <string>

namespace lbm {

enum class KernelIsa { V2 = 2, V3 = 3, V4 = 4 };

KernelIsa kernel_isa();                      // the choice (cached)
KernelIsa kernel_isa_best();                 // the widest the CPU supports
std::string kernel_isa_name(KernelIsa isa);  // "x86-64-v4 (AVX-512, 8 lanes)" ...

// The one of three variants (one per instruction set) that kernel_isa() chose.
template <class T>
T pick_isa(T v4, T v3, T v2) {
  const KernelIsa isa = kernel_isa();
  return isa == KernelIsa::V4 ? v4 : isa == KernelIsa::V3 ? v3 : v2;
}

}  // namespace lbm
