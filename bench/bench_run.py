#!/usr/bin/env python3
"""Whole-run benchmark: the paper-size bed (6 d x 6 d x 25 d, d/dx = 10, lattice 60 x 60 x ~325)
run for a fixed simulated time with YADE and with LIGGGHTS at a run profile (default quick),
printing wall seconds per simulated second split into DEM, fluid, coupling and output (the
drivers' own split: run.json `wall_split_s`, cases/yade/avalanche.py, cases/liggghts/avalanche.py).

    containers/run python3 bench/bench_run.py [--t-end 0.01] [--threads 2] [--theta 26]
        [--profile quick] [--backends yade,liggghts] [--yade-j N] [--work DIR] [--json FILE]

It runs the checkout's own builds (build/yade, build/bin/liggghts-lbm), as the workflow does
(immersed/run_backend.py: `yade -n -x ... --set threads=N`, the fluid's OpenMP threads;
YADE's DEM runs 1 thread unless --yade-j N gives `yade -j N`). To compare two versions, run it
from two checkouts (e.g. a `git worktree` of the older commit, built with `make build-inside`)
one after the other, on the same host with nothing else running.

The bed is synthetic, built here (no preparation needed; the same bed every time): monodisperse
grains of d = 0.69 mm on a body-centred tetragonal lattice (cell 1.2 d x 1.2 d x 1.058 d:
nearest neighbours along the body diagonals in contact, radius 0.4995 d), 5 x 5 cells per layer,
the lowest corner layer fixed (the rough base), H_s ~ 25 d: ~1200 mobile grains at nu ~ 0.69.
A crystal at rest tilted by theta creeps and settles (grains move by much less than dx per
fluid step), which is what a dense bed does before it fails; it is a timing bed, not a physical
initial state (use a prepared bed, cases/yade/prepare.py, for physics).
"""
import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
from immersed import bedio

D = 6.9e-4   # d_mean [m] (docs/physics.md section 1)
A_XY, A_Z = 1.2, math.sqrt(1.0 - 2 * 0.6 ** 2) * 2  # cell / d: body diagonal = d (touching)


def synthetic_bed(layers=24):
    """(grains DataFrame, meta) of the benchmark bed (see the module docstring)."""
    r = 0.4995 * D
    a, az = A_XY * D, A_Z * D
    rows = []
    for k in range(layers + 1):
        for j in range(5):
            for i in range(5):
                z0 = r + k * az
                rows.append(((i + 0.25) * a, (j + 0.25) * a, z0, k == 0))
                if k < layers:
                    rows.append(((i + 0.75) * a, (j + 0.75) * a, z0 + 0.5 * az, False))
    g = pd.DataFrame(rows, columns=["x", "y", "z", "fixed"])
    g["r"] = r
    g = pd.concat([g[g.fixed], g[~g.fixed].sort_values("z", kind="stable")], ignore_index=True)
    g["id"] = np.arange(len(g))
    z_base = float((g.z + g.r)[g.fixed].max())
    H_s = float(g.z[~g.fixed].max() - z_base)
    mob = g[~g.fixed]
    vol = float(np.sum(bedio.volume_below(mob.z, mob.r, z_base + H_s) - bedio.volume_below(mob.z, mob.r, z_base)))
    L = 5 * a
    meta = {"L_x": L, "L_y": L, "z_base": z_base, "H_s": H_s, "nu_0": vol / (L * L * H_s),
            "N_mobile": int((~g.fixed).sum()), "N_fixed": int(g.fixed.sum()), "d_mean": D, "seed": 0,
            "preparation": {"kind": "bench_run synthetic body-centred tetragonal crystal", "cell_d": [A_XY, A_XY, A_Z]},
            "code_version": "bench"}
    return g[["id", "x", "y", "z", "r", "fixed"]], meta


def run_backend(backend, bed, out, a):
    sets = ["--set", f"t_end={a.t_end}", "--set", f"threads={a.threads}",
            "--set", "checkpoint_every=1000", "--set", "progress_wall_s=1e9"]
    common = ["--bed", str(bed), "--profile", a.profile, "--theta", str(a.theta), "--out", str(out)] + sets
    if backend == "yade":
        cmd = ["yade"] + (["-j", str(a.yade_j)] if a.yade_j else []) + ["-n", "-x", "cases/yade/avalanche.py"] + common
    else:
        cmd = [sys.executable, "cases/liggghts/avalanche.py"] + common
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, errors="replace")
    if p.returncode != 0:
        sys.exit(f"bench_run.py: {backend} failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-3000:]}")
    run = json.loads((out / "run.json").read_text())
    w = run["wall_split_s"]
    t_sim = float(run["t_end"])
    g = pd.read_parquet(out / "grains.parquet")
    last = g[g.t == g.t.max()]
    return {"backend": backend + (f" -j {a.yade_j}" if backend == "yade" and a.yade_j else ""), "t_sim": t_sim,
            "wall": w["total"], **{k: w[k] / t_sim for k in ("dem", "fluid", "coupling", "output")},
            "per_sim_s": w["total"] / t_sim, "mean_speed": float(np.sqrt(last.vx ** 2 + last.vy ** 2 + last.vz ** 2).mean())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.01, help="simulated time [s]")
    ap.add_argument("--threads", type=int, default=2, help="the fluid's OpenMP threads (LIGGGHTS: OMP_NUM_THREADS)")
    ap.add_argument("--theta", type=float, default=26.0)
    ap.add_argument("--profile", default="quick")
    ap.add_argument("--backends", default="yade,liggghts")
    ap.add_argument("--yade-j", type=int, default=0, help="yade -j N (DEM threads); 0: as the workflow (1)")
    ap.add_argument("--work", default="", help="folder for the bed and the runs (default: a temporary one)")
    ap.add_argument("--json", default="")
    a = ap.parse_args()
    work = Path(a.work) if a.work else Path(tempfile.mkdtemp(prefix="bench_run."))
    work.mkdir(parents=True, exist_ok=True)
    grains, meta = synthetic_bed()
    bed, _ = bedio.write_bed(work, "bed_bench", grains, meta)
    rows = []
    for b in [x for x in a.backends.split(",") if x]:
        out = work / b
        if out.exists():
            subprocess.run(["rm", "-rf", str(out)], check=True)
        rows.append(run_backend(b, bed, out, a))
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))
    print(f"bed: synthetic crystal, {meta['N_mobile']} mobile + {meta['N_fixed']} fixed grains, "
          f"L = {meta['L_x'] / D:.1f} d, H_s = {meta['H_s'] / D:.1f} d, nu_0 = {meta['nu_0']:.3f}; profile "
          f"{a.profile}, theta {a.theta}, t_end {a.t_end} s, fluid threads {a.threads}; checkout {ROOT}")
    print("wall seconds per simulated second (run.json wall_split_s / t_end):")
    print("| backend | simulated s | wall s | total | DEM | fluid | coupling | output | mean grain speed at t_end [m/s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['backend']} | {r['t_sim']:.4f} | {r['wall']:.1f} | {r['per_sim_s']:.0f} | {r['dem']:.0f} | "
              f"{r['fluid']:.0f} | {r['coupling']:.0f} | {r['output']:.0f} | {r['mean_speed']:.2e} |")


if __name__ == "__main__":
    main()
