"""yade -n -x bench/yade_dem_cost.py BED.parquet NSTEPS: DEM-only cost of the avalanche law
in YADE on a bed (ViscElMat as cases/yade/avalanche.py, no fluid), theta 26, smoke law.
Prints RESULT {json}: wall seconds of O.run(NSTEPS), particles, us per particle-step."""
import json
import math
import sys
import time

from immersed import bedio
from yade import O, utils
from yade.wrapper import *  # noqa: E402,F401,F403

bed, meta = bedio.read_bed(sys.argv[1])
n = int(sys.argv[2])
kn, gn, kt, mu, rho, dt = 1e4, 0.057, 0.8e4, 0.4, 2600.0, 1e-6
th = math.radians(26)
O.periodic = True
O.cell.setBox(meta["L_x"], meta["L_y"], meta["z_base"] + meta["H_s"] + 30 * meta["d_mean"])
mat = O.materials.append(ViscElMat(density=rho, kn=2 * kn, cn=2 * gn, ks=2 * kt, cs=0, frictionAngle=math.atan(mu)))
for row in bed.itertuples():
    O.bodies.append(utils.sphere((row.x, row.y, row.z), row.r, material=mat, fixed=bool(row.fixed)))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                             [Law2_ScGeom_ViscElPhys_Basic()]),
             NewtonIntegrator(damping=0.0, gravity=(9.81 * math.sin(th), 0, -9.81 * math.cos(th)))]
O.dt = dt
O.run(100, True)      # warm-up: interactions created
t0 = time.time()
O.run(n, True)
w = time.time() - t0
print("RESULT " + json.dumps({"wall": w, "particles": len(bed), "steps": n, "us_per_particle_step": 1e6 * w / (n * len(bed))}))
