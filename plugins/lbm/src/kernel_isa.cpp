#include "lbm/kernel_isa.hpp"

#include <cstdlib>
#include <cstring>

#include "lbm/errors.hpp"

namespace lbm {

KernelIsa kernel_isa_best() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return KernelIsa::V4;
  if (__builtin_cpu_supports("x86-64-v3")) return KernelIsa::V3;
  return KernelIsa::V2;
}

namespace {
KernelIsa choose() {
  const KernelIsa best = kernel_isa_best();
  const char* e = std::getenv("LBM_ISA");
  if (!e || !*e) return best;
  KernelIsa want;
  if (!std::strcmp(e, "v2")) want = KernelIsa::V2;
  else if (!std::strcmp(e, "v3")) want = KernelIsa::V3;
  else if (!std::strcmp(e, "v4")) want = KernelIsa::V4;
  else throw ParameterError(std::string("LBM_ISA = '") + e + "' must be one of v2, v3, v4 (or unset: widest supported)");
  if (int(want) > int(best))
    throw ParameterError(std::string("LBM_ISA = ") + e + ": this CPU supports at most " + kernel_isa_name(best));
  return want;
}
}  // namespace

KernelIsa kernel_isa() {
  static const KernelIsa isa = choose();
  return isa;
}

std::string kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::V4:
      return "x86-64-v4 (AVX-512, 8 lanes)";
    case KernelIsa::V3:
      return "x86-64-v3 (AVX2+FMA, 4 lanes)";
    default:
      return "x86-64-v2 (SSE4.2, 2 lanes)";
  }
}

}  // namespace lbm
