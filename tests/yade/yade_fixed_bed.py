"""Run inside YADE: fixed spheres in a fully periodic fluid driven by a body force.
Steady state: the total hydrodynamic force on the grains balances the driving force
(fluid mass x acceleration). Prints RESULT {json}."""
import json
import sys

from yade import O
from yade.wrapper import *  # noqa

import yade_scenes  # noqa: E402  (this folder: tests/yade/conftest.py puts it on PYTHONPATH)

dx, rho_f, eta = 1e-4, 1000.0, 0.025
n = 16
dt_lbm = 0.5 * rho_f * dx * dx / (3 * eta)     # tau = 1
accel = 0.02                                      # [m/s^2] along x
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
e = yade_scenes.periodic_fixed_bed(n, dx, [(4, 4, 4), (12, 4, 8.5), (4, 12, 12), (12, 12, 3.3), (8, 8, 14.7)],
                                   2.6 * dx, dt_lbm, rho_f, eta, accel)
O.run(steps, True)
import lbmcore  # noqa: F401  (only to assert the module and the engine agree on the build)
prof = e.profiles()
fluid_nodes = n * n * n * (1 - prof["solidFraction"].mean())
print("RESULT " + json.dumps({"F_grains": list(e.totalHydroForce), "fluid_volume": fluid_nodes * dx**3,
                              "accel": accel, "rho": rho_f, "steps": e.fluidSteps,
                              "mean_ux": float(prof["ux"].mean())}))
