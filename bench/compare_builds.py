#!/usr/bin/env python3
"""Compare two builds of lbmcore on the same rich case, bitwise (1 OpenMP thread, so that the
per-thread force sums are added in the same order): moving spheres (BFL, refill, periodic
crossings), a no-slip bottom, a moving-wall or pressure top, body force. Used to check that the
in-place AA kernel reproduces the two-grid pull kernel exactly.

  containers/run env LBM_FUSED_LINKS=0 python3 bench/compare_builds.py --a build-baseline/python --b build/python
(LBM_FUSED_LINKS=0: the two-grid build then applies the links in a separate pass, as the AA
kernel does, so the force sums are added in the same order; with its fused links the forces
differ by round-off only, ~1e-16 relative.)
Each build runs in its own subprocess (same module name); prints max |a - b| per quantity and
relative to the quantity's largest value; the verdict is IDENTICAL (bitwise), EQUAL TO ROUND-OFF
(all within 1e-12 relative: e.g. the per-sphere force sums added in another order, the sphere
links in the kernel's sweep, LBM_FUSED_LINKS=1) or DIFFERENT.
--halfway: half-way bounce-back links instead of BFL; --b-per-node: b runs with
LBM_PER_NODE_LINKS=1, a with 0 (e.g. --a build/python --b build/python --halfway --b-per-node:
the per-node links against the separate pass in one build; densities at solid nodes then differ,
the per-node path reports rho0 there).
Also checks a version-2 checkpoint written by build a (if a writes v2) loads in build b and
continues identically.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np


def case(steps, top, ckpt_out=None, ckpt_in=None, split=None, halfway=False):
    import lbmcore
    dx, dt = 1e-4, 1e-4
    p = lbmcore.FluidParams(nx=40, ny=36, nz=44, dx=dx, dt=dt, rho=1000.0, eta=0.5 * 1000 * dx * dx / dt / 3 * 0.6,
                            quiet=True, interpolated_bb=not halfway, body_accel=[2e-4 * dx / dt ** 2, 0.0, -1e-4 * dx / dt ** 2])
    F = p.faces
    F[4] = lbmcore.Face.no_slip()
    F[5] = lbmcore.Face.moving_wall(0.01 * dx / dt, 0.0, 0.0) if top == "wall" else lbmcore.Face.pressure_outlet(0.0)
    p.faces = F
    f = lbmcore.Fluid(p)
    pos = np.array([[0.5, 10.0, 30.8], [20.0, 35.5, 12.0], [22.0, 18.0, 20.0], [8.0, 8.0, 6.0]])
    if top == "pressure":
        pos[0, 2] = 39.6  # touches the pressure layer
    r = np.array([3.6, 4.2, 5.1, 3.0])
    vel = np.array([[0.03, -0.004, 0.0], [0.0, 0.02, 0.003], [-0.015, 0.0, 0.002], [0.0, 0.0, 0.01]]) * dx / dt
    om = np.array([[0.0, 0.0, 0.002], [0.001, 0.0, 0.0], [0.0, 0.003, 0.0], [0.0, 0.0, 0.0]]) / dt
    start = 0
    if ckpt_in:
        f.load(ckpt_in)
        start = f.time_step_count()
    for it in range(start, steps):
        f.set_spheres((pos + it * vel * dt / dx) * dx, r * dx, vel=vel, omega=om)
        f.step(1)
        if ckpt_out and split and it + 1 == split:
            f.save(ckpt_out)
    return {"rho": f.density_field().tolist(), "u": f.velocity_field().tolist(), "F": f.forces().tolist(),
            "T": f.torques().tolist(), "step": f.time_step_count()}


def child(a):
    out = case(a.steps, a.top, a.ckpt_out, a.ckpt_in, a.split, a.halfway)
    with open(a.result, "w") as fp:
        json.dump(out, fp)


def run(moddir, steps, top, result, halfway=False, per_node=None, **kw):
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=os.path.abspath(moddir) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    if per_node is not None:
        env["LBM_PER_NODE_LINKS"] = "1" if per_node else "0"
    cmd = [sys.executable, __file__, "--child", "--steps", str(steps), "--top", top, "--result", result]
    if halfway:
        cmd.append("--halfway")
    for k, v in kw.items():
        cmd += [f"--{k.replace('_', '-')}", str(v)]
    subprocess.run(cmd, env=env, check=True)
    with open(result) as fp:
        return json.load(fp)


def diff(x, y):
    return {k: float(np.max(np.abs(np.array(x[k]) - np.array(y[k])))) for k in ("rho", "u", "F", "T")}


def rel(x, d):
    """max |a - b| relative to max |a| of each quantity"""
    return {k: d[k] / max(float(np.max(np.abs(np.array(x[k])))), 1e-300) for k in d}


ROUNDOFF = 1e-12  # relative: what a changed summation order of the per-sphere sums gives (~1e-15)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", default="build-baseline/python")
    ap.add_argument("--b", default="build/python")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--top", default="wall")
    ap.add_argument("--child", action="store_true")
    ap.add_argument("--result", default="")
    ap.add_argument("--ckpt-out", default="")
    ap.add_argument("--ckpt-in", default="")
    ap.add_argument("--split", type=int, default=0)
    ap.add_argument("--halfway", action="store_true", help="half-way bounce-back links instead of BFL")
    ap.add_argument("--b-per-node", action="store_true",
                    help="b with LBM_PER_NODE_LINKS=1, a with 0 (with --halfway: per-node links against the separate pass)")
    a = ap.parse_args()
    if a.child:
        return child(a)
    with tempfile.TemporaryDirectory() as td:
        ok = near = True
        for top in ("wall", "pressure"):
            pa, pb = (False, True) if a.b_per_node else (None, None)
            kw = dict(halfway=a.halfway)
            ra = run(a.a, a.steps, top, f"{td}/a.json", per_node=pa, **kw)
            rb = run(a.b, a.steps, top, f"{td}/b.json", per_node=pb, **kw)
            d = diff(ra, rb)
            print(f"top={top}, {a.steps} steps: max |a-b|: {d}")
            print(f"    relative to max |a|: " + ", ".join(f"{k} {v:.1e}" for k, v in rel(ra, d).items()))
            ok = ok and all(v == 0.0 for v in d.values())
            near = near and all(v <= ROUNDOFF for v in rel(ra, d).values())
            # checkpoint written by a at an odd step, continued by b
            split = a.steps // 2 + 1
            run(a.a, a.steps, top, f"{td}/c.json", ckpt_out=f"{td}/ck.bin", split=split, per_node=pa, **kw)
            rc = run(a.b, a.steps, top, f"{td}/d.json", ckpt_in=f"{td}/ck.bin", per_node=pb, **kw)
            d = diff(ra, rc)
            print(f"top={top}: checkpoint of a at step {split}, continued by b: max |diff|: {d}")
            print(f"    relative to max |a|: " + ", ".join(f"{k} {v:.1e}" for k, v in rel(ra, d).items()))
            ok = ok and all(v == 0.0 for v in d.values())
            near = near and all(v <= ROUNDOFF for v in rel(ra, d).values())
        print("IDENTICAL" if ok else (f"EQUAL TO ROUND-OFF (every quantity within {ROUNDOFF:g} of its max, relative)"
                                      if near else "DIFFERENT"))


if __name__ == "__main__":
    main()
