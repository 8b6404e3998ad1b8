"""Run inside YADE (yade -n -x yade_dem.py CASE): the DEM-only backend checks with
ViscElMat as cases/yade/avalanche.py sets it (per-material values doubled: YADE combines
them in series). CASE = collision | sliding. Prints RESULT {json}."""
import json
import math
import sys

import dem_law as L  # noqa: E402  (this folder: the test puts it on PYTHONPATH)
from yade import O, utils
from yade.wrapper import *  # noqa: E402,F401,F403

case = sys.argv[1]
V0 = float(sys.argv[2])
O.reset()
mat = O.materials.append(ViscElMat(density=L.RHO_S, kn=2 * L.KN, cn=2 * L.GAMMA_N, ks=2 * L.KT, cs=2 * L.GAMMA_T,
                                   frictionAngle=math.atan(L.MU)))
r = L.D / 2
if case == "collision":
    gap0 = 1e-6
    a = O.bodies.append(utils.sphere((-r - gap0 / 2, 0, 0), r, material=mat))
    b = O.bodies.append(utils.sphere((r + gap0 / 2, 0, 0), r, material=mat))
    O.bodies[a].state.vel = (V0 / 2, 0, 0)
    O.bodies[b].state.vel = (-V0 / 2, 0, 0)
    grav = (0, 0, 0)
    dt, nsteps = 1e-8, 4000
else:
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    m = L.MASS
    a = O.bodies.append(utils.sphere((0, 0, r - m * L.G / L.KN), r, material=mat))
    O.bodies[a].state.vel = (V0, 0, 0)
    O.bodies[a].state.blockedDOFs = "XYZ"
    grav = (0, 0, -L.G)
    dt, nsteps = 1e-6, 20000
rec = []
O.engines = [ForceResetter(),
             InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                             [Law2_ScGeom_ViscElPhys_Basic()]),
             NewtonIntegrator(damping=0, gravity=grav),
             PyRunner(command="rec.append(sample())", iterPeriod=1 if case == "collision" else 100)]


def sample():
    if case == "collision":
        A, B = O.bodies[0].state, O.bodies[1].state
        return (B.pos[0] - A.pos[0] - 2 * r, B.vel[0] - A.vel[0])
    s = O.bodies[a].state
    return (s.pos[0], s.vel[0])


O.dt = dt
O.run(nsteps, True)
if case == "collision":
    n_overlap = sum(1 for g, _ in rec if g < 0)
    out = {"duration": n_overlap * dt, "restitution": rec[-1][1] / V0, "dt": dt}
else:
    out = {"x_stop": O.bodies[a].state.pos[0], "v_end": O.bodies[a].state.vel[0], "dt": dt}
print("RESULT " + json.dumps(out))
