"""lbmpy's generated D3Q19 TRT kernel (SoA, fzyx layout) for bench_lbm.py: same box, same tau,
same magic parameter. Variants: streaming pattern 'pull' (two grids) or 'aa' (in place, even
and odd kernels), with pystencils' explicit SIMD vectorisation for the current CPU (AVX-512
here) or without (compiler auto-vectorisation), OpenMP on. Only the bulk kernel is timed (no
boundary handling; ours includes its periodic copies), compiled by pystencils' JIT.
Needs lbmpy (bench only: build/bench-venv, see docs/performance.md)."""
import time

import numpy as np


def build(nx, ny, nz, tau, magic, pattern="pull", simd=True):
    import pystencils as ps
    from lbmpy import LBMConfig, LBMOptimisation, LBStencil, Method, Stencil, create_lb_update_rule
    from lbmpy.advanced_streaming.utility import Timestep
    from lbmpy.relaxationrates import relaxation_rate_from_magic_number

    stencil = LBStencil(Stencil.D3Q19)
    omega = 1.0 / tau
    omega_m = float(relaxation_rate_from_magic_number(omega, magic))
    shape = (nx + 2, ny + 2, nz + 2)
    src, dst = ps.fields(f"src(19), dst(19): double[3D]", layout="fzyx")

    def arr():
        a = np.empty((19, shape[2], shape[1], shape[0]))
        return a.transpose(3, 2, 1, 0)  # (x, y, z, f) with x fastest, f slowest (SoA)

    cfg = ps.CreateKernelConfig(target=(ps.Target.X86_AVX512 if simd == "avx512" else ps.Target.X86_AVX) if simd else ps.Target.GenericCPU)
    cfg.cpu.openmp.enable = True
    cfg.cpu.openmp.schedule = "static"
    if simd:
        cfg.cpu.vectorize.enable = True
        cfg.cpu.vectorize.assume_inner_stride_one = True

    def kernel(timestep=None):
        kw = {}
        if timestep is not None:
            kw["timestep"] = timestep
        lc = LBMConfig(stencil=stencil, method=Method.TRT, relaxation_rates=[omega, omega_m], compressible=True,
                       streaming_pattern=pattern, **kw)
        lo = LBMOptimisation(symbolic_field=src, symbolic_temporary_field=dst, cse_global=True)
        ur = create_lb_update_rule(lbm_config=lc, lbm_optimisation=lo)
        return ps.create_kernel(ur, config=cfg).compile()

    w = np.array([1 / 3] + [1 / 18] * 6 + [1 / 36] * 12)
    if pattern == "pull":
        k = kernel()
        a, b = arr(), arr()
        a[...] = w
        b[...] = w
        state = {"a": a, "b": b}

        def step():
            k(src=state["a"], dst=state["b"])
            state["a"], state["b"] = state["b"], state["a"]
        return step
    if pattern == "aa":
        ke, ko = kernel(Timestep.EVEN), kernel(Timestep.ODD)
        a = arr()
        a[...] = w
        state = {"n": 0}

        def step():
            (ke if state["n"] % 2 == 0 else ko)(src=a)
            state["n"] += 1
        return step
    raise ValueError(pattern)


def time_steps(step, steps):
    t0 = time.perf_counter()
    for _ in range(steps):
        step()
    return time.perf_counter() - t0
