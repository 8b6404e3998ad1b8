"""Run inside YADE: immersed/yadescene.relax on a bed settled under a soft contact law,
then relaxed under a law 1000x stiffer (as the paper's kn = 1e6 on a bed prepared at 3e3,
scaled to a fast test). Prints RESULT {json} with, for the staged relaxation, the stages,
the unbalanced ratio, the mobile grains' coordination number before and after and the
vertical force the base carries against the bed's weight; and the one-line refusal of a
relaxation given too little time to come to rest."""
import json
import math

import numpy as np
import pandas as pd
from yade import O

from immersed import yadescene

d, rho, g = 2e-3, 2600.0, 9.81
kn_soft, kn_stiff = 10.0, 1.0e4
m = rho * math.pi / 6 * d**3


def law(kn):
    zeta = 0.456                                   # restitution 0.2
    return {"kn": kn, "kt_over_kn": 0.8, "gamma_n": 2 * zeta * math.sqrt(kn * m / 2), "gamma_t": 0.0,
            "rho_s": rho, "mu_s": 0.4, "dt_dem": 0.05 * math.pi * math.sqrt(m / 2 / kn_stiff)}


rows = [((i + 0.5) * d, (j + 0.5) * d, 0.5 * d, 0.5 * d, True) for i in range(4) for j in range(4)]
rng = np.random.default_rng(3)
for k in range(5):                                 # a jittered lattice, 4 % gaps: it settles in a few ms
    for i in range(4):
        for j in range(4):
            x, y = rng.uniform(-0.02, 0.02, 2) * d
            rows.append(((i + 0.5) * d + x, (j + 0.5) * d + y, (1.52 + 1.04 * k) * d, 0.5 * d * rng.uniform(0.96, 1.0),
                         False))
bed = pd.DataFrame(rows, columns=["x", "y", "z", "r", "fixed"])
meta = {"L_x": 4 * d, "L_y": 4 * d}


class Refused(Exception):
    pass


def die(msg):
    raise Refused(msg)


def z_mobile():
    mob = {b.id for b in O.bodies if b.dynamic}
    n = sum((i.id1 in mob) + (i.id2 in mob) for i in O.interactions if i.isReal and i.phys.normalForce.norm() > 0)
    return n / len(mob)


def base_force():
    """Vertical force of the fixed grains on the mobile ones [N]."""
    f = 0.0
    for i in O.interactions:
        if not i.isReal:
            continue
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        if b1.dynamic != b2.dynamic:
            fn = i.phys.normalForce + i.phys.shearForce   # force on body 2 (YADE: applied -F on 1, +F on 2)
            f += fn[2] if b2.dynamic else -fn[2]
    return f


out = {}
P_soft = law(kn_soft)
yadescene.build_scene(bed, meta, P_soft, 12 * d)
yadescene.relax(g, P_soft, die, stage_time=2.0)    # the "preparation": at rest under the soft law
O.saveTmp("soft")
out["z_soft"] = z_mobile()
P = law(kn_stiff)
weight = sum(b.state.mass for b in O.bodies if b.dynamic) * g
steps, ub, stages = yadescene.relax(g, P, die, kn_from=kn_soft)
out.update(stages=stages, unbalanced=ub, steps=steps, z_stiff=z_mobile(), base_over_weight=base_force() / weight,
           kn_contacts=sorted({round(i.phys.kn, 6) for i in O.interactions if i.isReal}),
           kn_material=O.materials[0].kn)
O.loadTmp("soft")
try:
    yadescene.relax(g, P, die, kn_from=kn_soft, stage_time=P["dt_dem"] * 200)
    out["refusal"] = None
except Refused as e:
    out["refusal"] = str(e)
print("RESULT " + json.dumps(out))
