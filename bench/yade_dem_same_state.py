"""yade -n -x bench/yade_dem_same_state.py BED.parquet THETA T_END EVERY OUT.csv [KN]: the
bed dry in YADE under the campaign profile's contact law (immersed/yadescene.py, as
cases/yade/avalanche.py builds it), tilted by THETA deg under the buoyant weight, from rest;
writes t, the mobile grains' centre-of-mass velocity (vx, vz) and mean |omega_y| every EVERY
DEM steps to OUT.csv. Companion of bench/dem_same_state.py."""
import math
import sys

import numpy as np
from immersed import bedio, runparams, yadescene
from yade import O
from yade.wrapper import *  # noqa: E402,F401,F403

bed, meta = bedio.read_bed(sys.argv[1])
theta, t_end, every, out = float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
sets = [f"kn={sys.argv[6]}"] if len(sys.argv) > 6 else []
P = runparams.load("campaign", sets, lambda m: sys.exit(f"yade_dem_same_state.py: error: {m}"))
th = math.radians(theta)
geff = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
yadescene.build_scene(bed, meta, P, float(bed.z.max()) + 20 * meta["d_mean"])
mobile = [b for b in O.bodies if b.dynamic]
mass = np.array([b.state.mass for b in mobile])
rows = []


def sample():
    v = np.array([[b.state.vel[0], b.state.vel[2], abs(b.state.angVel[1])] for b in mobile])
    rows.append((O.time, float(mass @ v[:, 0] / mass.sum()), float(mass @ v[:, 1] / mass.sum()), float(v[:, 2].mean())))


O.engines = [ForceResetter(), *yadescene.contact_engines(),
             NewtonIntegrator(damping=0.0, gravity=(geff * math.sin(th), 0.0, -geff * math.cos(th))),
             PyRunner(command="sample()", iterPeriod=every, initRun=True)]
O.dt = P["dt_dem"]
O.run(int(round(t_end / O.dt)), True)
np.savetxt(out, np.array(rows), header="t vx vz omega_y_abs_mean", comments="")
