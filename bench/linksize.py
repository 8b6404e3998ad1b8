"""Cost of the sphere-link pass per link vs box height, from L3-resident to DRAM: bench_lbm.py's
bed (radius 5 dx, BCC, solid fraction ~0.6) cut to the lower 70 % of a 60 x 60 x nz box.
Tells whether the link pass is limited by memory (ns per link falls when the box fits the L3)
or by the work per link (it does not: docs/performance.md; the measurement in docs/results-log.md).
usage: OMP_NUM_THREADS=1 containers/run python3 bench/linksize.py NZ [NZ ...]
       (lbmcore from PYTHONPATH: containers/run puts build/python there)"""
import sys

import numpy as np

import bench_lbm as B   # this folder (the script's own folder is on sys.path)
for nz in [int(a) for a in sys.argv[1:]]:
    fs = B.fluid(nz)
    rng = np.random.default_rng(0)
    pos, r = B.spheres_bcc(rng)
    keep = pos[:, 2] < (0.7 * nz - 6) * B.DX
    pos, r = pos[keep], r[keep]
    vel = rng.normal(0, 0.01, pos.shape); om = rng.normal(0, 10.0, pos.shape)
    fs.set_spheres(pos, r, vel=vel, omega=om); fs.step(2)
    nl = fs.n_links()
    steps = max(10, int(3e6 / nl))
    res = []
    for rd in range(3):
        fs.reset_timings()
        for _ in range(steps):
            fs.step(1)
        tm = fs.timings()
        res.append((tm["sphere_bc"] / steps, tm["kernel"] / steps))
    sb, kn = np.median(np.array(res), axis=0)
    MB = (B.NX + 2) * (B.NY + 2) * (nz + 2) * 152 / 1e6
    print(f"nz {nz:4d} ({MB:5.0f} MB) spheres {len(r):4d} links {nl:8d}: links {1e3*sb:6.2f} ms = {1e9*sb/nl:5.1f} ns/link; kernel {1e9*kn/(B.NX*B.NY*nz):5.1f} ns/node", flush=True)
