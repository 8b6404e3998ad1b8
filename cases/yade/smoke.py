"""Smoke YADE run of the project: grains settling through the LBM fluid onto a rough base
of fixed grains in a periodic cell (LBMFluidEngine, d/dx = 5, c = 3 m/s, buoyancy by the
engine, constant-pressure top). Writes run.json (parameters, code
version, result) and grains.parquet (final grain states) atomically into --out.

    yade -n -x cases/yade/smoke.py --out results/smoke-script/yade       # batch
    yade cases/yade/smoke.py                                       # with the 3D view
"""
import argparse
import os
import sys
import time

from yade import O
from yade.wrapper import *   # noqa: F401,F403  (engines, materials; LBMFluidEngine too)
from yade import utils
from yade import config as yade_config
from yade.minieigenHP import Vector3

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--out", default="results/smoke-script/yade", help="output folder")
ap.add_argument("--n-grains", type=int, default=9, help="mobile grains [-], 1..27")
ap.add_argument("--t-end", type=float, default=0.02, help="simulated time [s], > 0")
args = ap.parse_args(sys.argv[1:])
if not 1 <= args.n_grains <= 27:
    sys.exit(f"smoke.py: error: --n-grains = {args.n_grains} must be in 1..27")
if not args.t_end > 0:
    sys.exit(f"smoke.py: error: --t-end = {args.t_end} must be > 0 [s]")

d, rho_s, rho_f, g = 6.9e-4, 2600.0, 1000.0, 9.81
L = 6 * d
O.reset()
O.periodic = True
O.cell.setBox(L, L, 30 * d)
mat = O.materials.append(FrictMat(density=rho_s, young=5e7, poisson=0.5, frictionAngle=0.38))
import random
random.seed(1)
for i in range(6):           # rough base: a fixed layer
    for j in range(6):
        O.bodies.append(utils.sphere(((i + 0.5) * d, (j + 0.5) * d, 0.5 * d), d / 2, fixed=True, material=mat))
for k in range(args.n_grains):
    c = ((k % 3 + 0.5) * L / 3, (k // 3 % 3 + 0.5) * L / 3, 5 * d + 2.0 * d * (k // 9))   # gaps >= 0.7 d
    O.bodies.append(utils.sphere(c, d / 2 * random.uniform(0.86, 1.14), material=mat))
buoyancy = Vector3(0, 0, 0)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    LBMFluidEngine(label="fluid", dx=d / 5, zBottom=-0.6 * d, zTop=20 * d, rho=rho_f, eta=0.025, latticeVelocity=3.0),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, -g)),
]
O.dt = 0.5 * utils.PWaveTimeStep()
t0 = time.time()
O.run(int(args.t_end / O.dt), True)
wall = time.time() - t0

mob = [b for b in O.bodies if not b.state.blockedDOFs]
zmax = max(b.state.pos[2] for b in mob)
vmax = max(b.state.vel.norm() for b in mob)
vz_mean = sum(b.state.vel[2] for b in mob) / len(mob)
stokes = 2 / 9 * (rho_s - rho_f) * g * (d / 2) ** 2 / 0.025
os.makedirs(args.out, exist_ok=True)


from immersed import bedio, provenance  # noqa: E402  (atomic writes of the common formats; code version)
import pandas as pd  # noqa: E402
cols = {k: [] for k in ["t", "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "r", "fixed"]}
for b in O.bodies:
    s = b.state
    for k, v in zip(cols, [O.time, b.id, *s.pos, *s.vel, *s.angVel, b.shape.radius, bool(s.blockedDOFs)]):
        cols[k].append(v)
bedio.write_table(os.path.join(args.out, "grains.parquet"), pd.DataFrame(cols))
commit = provenance.code_version()
run = {"case": "smoke", "backend": "yade", "status": "done", "t_end": O.time, "dt_DEM": O.dt,
       "n_mobile": len(mob), "d_mean": d, "rho_s": rho_s, "rho_f": rho_f, "g": g,
       "wall_time_s": wall, "tau": O.engines[3].tau, "dt_LBM": O.engines[3].dtLBM,
       "substeps": O.engines[3].substeps, "lattice": list(O.engines[3].latticeSize), "max_mach": O.engines[3].maxMach, "max_grain_height_m": zmax, "max_grain_speed_m_s": vmax, "mean_vz_m_s": vz_mean, "stokes_velocity_m_s": stokes,
       "engine_version": O.engines[3].version, "git_commit": commit, "yade_version": yade_config.version}
bedio.write_json(os.path.join(args.out, "run.json"), run)
print(f"smoke: {len(mob)} grains settling in fluid, t = {O.time:.4f} s in {wall:.1f} s wall, "
      f"mean v_z = {vz_mean:.4g} m/s (isolated-sphere Stokes velocity {-stokes:.4g} m/s), max Mach {O.engines[3].maxMach:.3f}")
