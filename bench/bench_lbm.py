#!/usr/bin/env python3
"""LBM core benchmark (issue 8), everything for one thread count measured in ONE process,
interleaved repeat by repeat (the host is shared and noisy: only same-process ratios count):

  * the roofline: the in-place copy of the same 19 arrays (lbmcore.bandwidth_test pattern
    'inplace': one block of the padded lattice size, every population read and written back,
    no arithmetic), in MLUPS; the AA kernel moves exactly these bytes (304 B per node in
    double), so no kernel of this layout can beat it. The kernel is reported as a fraction of it.
    For reference also the kernel-shaped two-block test (pattern 'kernel', 456 B per node counted:
    read + write + write-allocate of a two-grid kernel), whose GB/s / 304 B the older tables
    called the roofline: on hosts whose prefetchers do not follow its 38 streams it reads below
    the copy rate, and fractions above 100 % of it came out.
  * our kernel, 60 x 60 x 350 nodes, no-slip bottom, constant-pressure top, x/y periodic:
    fluid only, and with 1000 moving spheres (d/dx = 10, BCC, solid fraction ~0.6 in the
    lower 70 %, positions changed every step, BFL links; --links bfl,halfway,halfway-per-node: each
    variant on its own copy of the bed, interleaved, one table row each).
  * lbmpy's generated D3Q19 TRT kernel (bench/lbmpy_kernel.py) on the same box, variants
    {aa, pull} x {AVX-512, AVX} (pystencils' explicit SIMD), the best one is compared.

  make bench-venv      # once: lbmpy + pystencils pinned (bench/requirements-lbmpy.txt) in build/bench-venv
  containers/run build/bench-venv/bin/python bench/bench_lbm.py [--repeats 5] [--steps 10] [--threads 1,2]
      [--module-dir build/python] [--no-lbmpy] [--variants aa:avx512,aa:avx,pull:avx512,pull:avx]
      [--links bfl,halfway,halfway-per-node]
Without lbmpy importable the script stops and names that command (--no-lbmpy: skip the comparison).
Threads via OMP_NUM_THREADS (set before lbmcore/lbmpy load), so the script runs one child
process per thread count. Prints a markdown table; --json FILE also writes the raw numbers.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

NX, NY, NZ = 60, 60, 350
DX, DT, RHO = 6.9e-5, 2.3e-5, 1000.0  # paper resolution: d/dx = 10, c = 3 m/s
ETA = 0.025
B_TWO_GRID = 456.0  # 19 x 8 B x (read + write + write-allocate)
B_IN_PLACE = 304.0  # 19 x 8 B x (read + write)


def spheres_bcc(rng):
    """1000 spheres of radius 5 dx on a BCC lattice (cell 12 dx) filling the lower 70 % of the
    box: solid fraction ~0.6 in that region, jittered by 0.15 dx."""
    pos = []
    for k in range(20):
        for j in range(5):
            for i in range(5):
                for off in (0.0, 0.5):
                    pos.append([(i + off + 0.25) * 12, (j + off + 0.25) * 12, (k + off + 0.3) * 12])
    pos = np.array(pos, dtype=float) + rng.uniform(-0.15, 0.15, (len(pos), 3))
    return pos * DX, np.full(len(pos), 5.0 * DX)


# the sphere-link variants (--links): scheme and placement
LINK_VARIANTS = {
    "bfl": dict(interpolated=True, per_node=False),          # BFL, separate pass (the default)
    "halfway": dict(interpolated=False, per_node=False),     # half-way bounce-back, separate pass
    "halfway-per-node": dict(interpolated=False, per_node=True),  # half-way, per node in the kernel's sweep
}


def fluid(nz=NZ, interpolated=True, per_node=False):
    """The benchmark's fluid: NX x NY x nz, no-slip bottom, constant-pressure top, x/y periodic
    (lbmcore imported here: the caller sets OMP_NUM_THREADS and PYTHONPATH first).
    per_node: FluidParams.links_per_node (builds without it: only False)."""
    import lbmcore
    kw = {"links_per_node": True} if per_node else {}
    p = lbmcore.FluidParams(nx=NX, ny=NY, nz=nz, dx=DX, dt=DT, rho=RHO, eta=ETA, quiet=True,
                            interpolated_bb=interpolated, **kw)
    F = p.faces
    F[4] = lbmcore.Face.no_slip()
    F[5] = lbmcore.Face.pressure_outlet(0.0)
    p.faces = F
    return lbmcore.Fluid(p)


def med(x):
    return float(np.median(x))


def run_one(threads, repeats, steps, variants, links=("bfl",)):
    import lbmcore
    nodes = NX * NY * NZ
    padded = (NX + 2) * (NY + 2) * (NZ + 2)

    f0 = fluid()
    f0.step(2)
    rng = np.random.default_rng(0)
    pos, r = spheres_bcc(rng)
    vel = rng.normal(0, 0.01, pos.shape)  # m/s: 0.0077 dx per step displacement scale
    om = rng.normal(0, 10.0, pos.shape)
    FS, state = {}, {}
    for lv in links:  # one fluid per link variant, the same sphere motion in each
        FS[lv] = fluid(**LINK_VARIANTS[lv])
        FS[lv].set_spheres(pos, r, vel=vel, omega=om)
        FS[lv].step(2)
        state[lv] = pos
    fs = FS[links[0]]
    lb = {}
    lb_err = {}
    if variants:
        try:
            import lbmpy_kernel
            for v in variants:
                pat, simd = v.split(":")
                try:
                    st = lbmpy_kernel.build(NX, NY, NZ, f0.tau, 3.0 / 16.0, pat, simd)
                    st()
                    st()
                    lb[v] = st
                except Exception as e:  # report precisely, go on
                    lb_err[v] = f"{type(e).__name__}: {str(e)[:200]}"
        except ImportError as e:
            lb_err["import"] = f"lbmpy not importable: {e}"
    T = {k: [] for k in ("bw", "bw_inplace", "fluid", "spheres")}
    T.update({"lbmpy " + v: [] for v in lb})
    phases = {lv: [] for lv in links}
    for rep in range(repeats):
        T["bw"].append(lbmcore.bandwidth_test(padded, threads, 3, "kernel"))
        T["bw_inplace"].append(lbmcore.bandwidth_test(padded, threads, 3, "inplace"))
        f0.reset_timings()
        t0 = time.perf_counter()
        f0.step(steps)
        T["fluid"].append(time.perf_counter() - t0)
        T.setdefault("fluid_kernel", []).append(f0.timings()["kernel"])
        T.setdefault("fluid_faces", []).append(f0.timings()["faces"])
        for v, st in lb.items():
            T["lbmpy " + v].append(lbmpy_kernel.time_steps(st, steps))
        for lv in links:
            fv = FS[lv]
            fv.reset_timings()
            t0 = time.perf_counter()
            for _ in range(steps):
                state[lv] = state[lv] + vel * DT
                fv.set_spheres(state[lv], r, vel=vel, omega=om)
                fv.step(1)
            T.setdefault("spheres " + lv, []).append(time.perf_counter() - t0)
            tm = fv.timings()
            phases[lv].append({k: 1e3 * tm[k] / steps for k in ("flagging", "links", "sphere_bc", "kernel", "faces", "guard")})
            if "spheres_reflagged" in tm:  # builds with footprint margins
                T.setdefault("reflagged " + lv, []).append(tm["spheres_reflagged"] / steps)
    T["spheres"] = T["spheres " + links[0]]
    out = {"threads": threads, "repeats": repeats, "steps": steps, "n_spheres": len(r), "n_links": fs.n_links(),
           "solid_fraction_lower70": float(fs.solid_field()[:, :, : int(0.7 * NZ)].mean())}
    out["GBps"] = med(T["bw"])
    out["roofline_inplace_MLUPS"] = out["GBps"] * 1e9 / B_IN_PLACE / 1e6
    out["roofline_twogrid_MLUPS"] = out["GBps"] * 1e9 / B_TWO_GRID / 1e6
    out["inplace_copy_MLUPS"] = med(T["bw_inplace"]) * 1e9 / B_IN_PLACE / 1e6
    mlups = lambda ts: nodes * steps / med(ts) / 1e6  # noqa: E731
    out["fluid_MLUPS"] = mlups(T["fluid"])
    out["fluid_kernel_only_MLUPS"] = mlups(T["fluid_kernel"])  # bulk kernel alone (no face copies)
    out["fluid_faces_ms"] = 1e3 * med(T["fluid_faces"]) / steps
    out["spheres_MLUPS"] = mlups(T["spheres"])
    out["fluid_ms"] = 1e3 * med(T["fluid"]) / steps
    out["spheres_ms"] = 1e3 * med(T["spheres"]) / steps
    out["spheres_over_fluid"] = out["spheres_ms"] / out["fluid_ms"]
    # roofline = the in-place copy rate (per-repeat ratios: same repeat, adjacent in time, are
    # less noisy than ratios of medians)
    out["fraction_roofline"] = out["fluid_MLUPS"] / out["inplace_copy_MLUPS"]
    out["fraction_roofline_per_repeat_median"] = med(
        [nodes * steps / tf / 1e6 / (g * 1e9 / B_IN_PLACE / 1e6) for tf, g in zip(T["fluid"], T["bw_inplace"])])
    out["kernel_only_fraction_roofline"] = out["fluid_kernel_only_MLUPS"] / out["inplace_copy_MLUPS"]
    out["lbmpy_MLUPS"] = {v: mlups(T["lbmpy " + v]) for v in lb}
    out["lbmpy_errors"] = lb_err
    if lb:
        best = max(out["lbmpy_MLUPS"], key=out["lbmpy_MLUPS"].get)
        out["lbmpy_best"] = best
        out["ours_over_lbmpy"] = out["fluid_MLUPS"] / out["lbmpy_MLUPS"][best]
        out["ours_over_lbmpy_per_repeat_median"] = med([tb / tf for tf, tb in zip(T["fluid"], T["lbmpy " + best])])
        out["kernel_only_over_lbmpy_per_repeat_median"] = med(
            [tb / tf for tf, tb in zip(T["fluid_kernel"], T["lbmpy " + best])])
    out["links_variants"] = list(links)
    out["by_links"] = {}
    for lv in links:
        ph = phases[lv]
        out["by_links"][lv] = {
            "n_links": FS[lv].n_links(), "spheres_MLUPS": mlups(T["spheres " + lv]),
            "spheres_ms": 1e3 * med(T["spheres " + lv]) / steps,
            "spheres_over_fluid": 1e3 * med(T["spheres " + lv]) / steps / out["fluid_ms"],
            "spheres_over_fluid_per_repeat_median": med([ts / tf for ts, tf in zip(T["spheres " + lv], T["fluid"])]),
            "ms_per_step_spheres": {k: med([p_[k] for p_ in ph]) for k in ph[0]},
            "reflagged_per_step": med(T["reflagged " + lv]) if "reflagged " + lv in T else float("nan")}
    first = out["by_links"][links[0]]
    out["ms_per_step_spheres"] = first["ms_per_step_spheres"]
    out["reflagged_per_step"] = first["reflagged_per_step"]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--child", type=int, default=0)
    ap.add_argument("--module-dir", default="", help="directory holding the lbmcore module to benchmark")
    ap.add_argument("--variants", default="aa:avx512,aa:avx,pull:avx512,pull:avx")
    ap.add_argument("--no-lbmpy", action="store_true")
    ap.add_argument("--json", default="")
    ap.add_argument("--links", default="bfl", help="sphere-link variants, comma separated: " + ", ".join(LINK_VARIANTS)
                    + " (each its own fluid, interleaved in the same process; the main table shows the first)")
    a = ap.parse_args()
    if a.repeats < 3:
        sys.exit("bench_lbm.py: error: --repeats = %d must be >= 3 (medians)" % a.repeats)
    variants = [] if a.no_lbmpy else [v for v in a.variants.split(",") if v]
    if variants and not a.child:
        try:
            import lbmpy  # noqa: F401
        except ImportError:
            sys.exit("bench_lbm.py: error: lbmpy is not importable by " + sys.executable + "; install the pinned "
                     "comparison with `make bench-venv` and run `containers/run build/bench-venv/bin/python "
                     "bench/bench_lbm.py`, or pass --no-lbmpy")
    links = tuple(v for v in a.links.split(",") if v)
    for v in links:
        if v not in LINK_VARIANTS:
            sys.exit(f"bench_lbm.py: error: --links {v}: unknown (known: {', '.join(LINK_VARIANTS)})")
    if a.child:
        print(json.dumps(run_one(a.child, a.repeats, a.steps, variants, links)))
        return
    rows = []
    for t in [int(x) for x in a.threads.split(",")]:
        env = dict(os.environ, OMP_NUM_THREADS=str(t), OMP_PROC_BIND="close")
        if a.module_dir:
            env["PYTHONPATH"] = os.path.abspath(a.module_dir) + os.pathsep + env.get("PYTHONPATH", "")
        cmd = [sys.executable, __file__, "--child", str(t), "--repeats", str(a.repeats), "--steps", str(a.steps),
               "--variants", ",".join(variants) if variants else "", "--links", ",".join(links)]
        if a.no_lbmpy:
            cmd.append("--no-lbmpy")
        res = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if res.returncode != 0:
            sys.exit(f"bench_lbm.py: child with {t} threads failed:\n{res.stderr[-3000:]}")
        rows.append(json.loads(res.stdout.strip().splitlines()[-1]))
    if a.json:
        with open(a.json, "w") as fp:
            json.dump(rows, fp, indent=1)
    print(f"box {NX}x{NY}x{NZ} (z- no-slip, z+ pressure, x/y periodic), median of {a.repeats} repeats x "
          f"{a.steps} steps, one process per thread count, measurements interleaved"
          + (f", lbmcore from {a.module_dir}" if a.module_dir else ""))
    print("roofline: the in-place copy of the 19 population arrays (bandwidth_test 'inplace', 304 B/node); "
          "'kernel-shaped GB/s': the two-block 38-stream test, for reference only")
    print("| threads | roofline (in-place copy) MLUPS | ours fluid-only MLUPS | of roofline (median / per-repeat) "
          "| ours 1000 spheres MLUPS | step time spheres / fluid-only | lbmpy best MLUPS "
          "| ours / lbmpy (median / per-repeat) | kernel-shaped GB/s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        lbs = f"{r['lbmpy_MLUPS'][r['lbmpy_best']]:.1f} ({r['lbmpy_best']})" if "lbmpy_best" in r else "n/a"
        rat = (f"{r['ours_over_lbmpy']:.2f} / {r['ours_over_lbmpy_per_repeat_median']:.2f}"
               if "lbmpy_best" in r else "n/a")
        print(f"| {r['threads']} | {r['inplace_copy_MLUPS']:.1f} | "
              f"{r['fluid_MLUPS']:.1f} | {100 * r['fraction_roofline']:.0f} % / "
              f"{100 * r['fraction_roofline_per_repeat_median']:.0f} % | {r['spheres_MLUPS']:.1f} | "
              f"{r['spheres_over_fluid']:.2f} | {lbs} | {rat} | {r['GBps']:.1f} |")
    print("bulk kernel alone (our step minus the face copies; lbmpy's number is its bare kernel too):")
    for r in rows:
        k = r.get("kernel_only_over_lbmpy_per_repeat_median")
        print(f"  {r['threads']} threads: kernel-only {r['fluid_kernel_only_MLUPS']:.1f} MLUPS = "
              f"{100 * r['kernel_only_fraction_roofline']:.0f} % of the roofline (in-place copy), "
              f"faces {r['fluid_faces_ms']:.2f} ms/step" + (f", kernel-only / lbmpy (per repeat) {k:.2f}" if k else ""))
    print("lbmpy variants (MLUPS, median):")
    for r in rows:
        print(f"  {r['threads']} threads: " + ", ".join(f"{k} {v:.1f}" for k, v in r["lbmpy_MLUPS"].items())
              + ("; errors: " + "; ".join(f"{k}: {v}" for k, v in r["lbmpy_errors"].items()) if r["lbmpy_errors"] else ""))
    print("ms per step with 1000 spheres (median; sphere BC of the per-node links: their time inside the sweep):")
    print("| links | threads | flagging | links | sphere BC | kernel | faces | guard | step with spheres | fluid-only step "
          "| spheres / fluid-only (median / per-repeat) | MLUPS with spheres | ns per link (sphere BC) "
          "| spheres re-flagged per step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for lv in links:
        for r in rows:
            b = r["by_links"][lv]
            m = b["ms_per_step_spheres"]
            print(f"| {lv} | {r['threads']} | {m['flagging']:.2f} | {m['links']:.2f} | {m['sphere_bc']:.2f} | "
                  f"{m['kernel']:.2f} | {m['faces']:.2f} | {m['guard']:.2f} | {b['spheres_ms']:.2f} | {r['fluid_ms']:.2f} | "
                  f"{b['spheres_over_fluid']:.2f} / {b['spheres_over_fluid_per_repeat_median']:.2f} | "
                  f"{b['spheres_MLUPS']:.1f} | {1e6 * m['sphere_bc'] / b['n_links']:.1f} | {b['reflagged_per_step']:.0f} |")
    r0 = rows[0]
    print(f"spheres: {r0['n_spheres']}, solid fraction in the lower 70 %: {r0['solid_fraction_lower70']:.3f}, "
          f"links: {r0['n_links']}")


if __name__ == "__main__":
    main()
