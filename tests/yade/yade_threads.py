"""Run inside YADE (started without -j: one OpenMP thread): the same periodic fluid driven
through fixed grains with LBMFluidEngine.threads = 1 and = 2, then a third engine with
threads = 0 (YADE's count), and a bad value; then half-way links with linksPerNode off and on.
Prints RESULT {json}: the total hydrodynamic force after the steps and the thread count each
startup log names, whether threads / linksPerNode are saved with the scene, and the startup log
and force of the two link placements."""
import json
import re
import sys

from yade import O
from yade.wrapper import *  # noqa
import os

import yade_scenes  # noqa: E402  (this folder: tests/yade/conftest.py puts it on PYTHONPATH)

dx, rho_f, eta, n = 1e-4, 1000.0, 0.025, 40   # 40^3 nodes: above the core's parallel threshold
dt_lbm = 0.5 * rho_f * dx * dx / (3 * eta)     # tau = 1
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 100


def run(threads):
    e = yade_scenes.periodic_fixed_bed(n, dx, [(10, 10, 10), (30, 10, 21), (10, 30, 30), (30, 30, 8), (20, 20, 36)],
                                       6.3 * dx, dt_lbm, rho_f, eta, 0.02, threads=threads)
    log = e.startupLog()
    O.run(steps, True)
    nt = int(re.search(r"(\d+) OpenMP threads", log).group(1))
    return list(e.totalHydroForce), nt


res = {}
for t in (1, 2, 0):
    F, nt = run(t)
    res[f"F{t}"], res[f"threads{t}"] = F, nt
# the scene format: `threads` is not saved (scenes saved before it existed must still load)
import os, tempfile  # noqa: E401,E402
with tempfile.TemporaryDirectory() as d:
    O.save(os.path.join(d, "s.xml"))
    xml = open(os.path.join(d, "s.xml")).read()
res["saved_threads"], res["saved_machWarn"] = "<threads" in xml, "<machWarn" in xml
res["saved_linksPerNode"] = "<linksPerNode" in xml
# linksPerNode reaches the fluid: half-way links per node, the same total force as the
# separate half-way pass to the per-node path's accuracy (fixed spheres: wall velocity 0)
for lpn in (False, True):
    e = yade_scenes.periodic_fixed_bed(n, dx, [(10, 10, 10), (30, 10, 21), (10, 30, 30), (30, 30, 8), (20, 20, 36)],
                                       6.3 * dx, dt_lbm, rho_f, eta, 0.02, threads=1, interpolated=False,
                                       linksPerNode=lpn)
    res[f"log_lpn{int(lpn)}"] = e.startupLog()
    O.run(steps, True)
    res[f"F_lpn{int(lpn)}"] = list(e.totalHydroForce)
try:
    run(-1)
    res["bad"] = ""
except Exception as ex:  # noqa: BLE001
    res["bad"] = str(ex)
print("RESULT " + json.dumps(res))
