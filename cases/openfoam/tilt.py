"""Between the settle and run stages of Allrun (settle_time > 0): make the settled,
untilted bed the state at t = 0 of the tilted run.

    python3 tilt.py CASE

Moves the cloud of the last time folder of the settle stage to 0 (the grains keep their
small residual velocities and contact histories: zeroing the velocities of contacts at
the Coulomb limit makes v1912 divide 0 by 0; the fluid restarts at rest), rewrites
0/p as the settled excess pressure plus the hydrostatic pressure of the tilted gravity
(constant/tilt.json, written by avalanche.py: g, cell centres, jump and top values in
case units), and installs constant/g.run as constant/g.
"""
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from immersed import foamio


def main(case):
    case = Path(case)
    tj = json.loads((case / "constant" / "tilt.json").read_text())
    times = sorted((float(p.name), p) for p in case.iterdir() if p.is_dir() and _num(p.name) and float(p.name) > 0)
    if not times:
        sys.exit("tilt.py: error: no settled time folder")
    t_s, src = times[-1]
    n = tj["ncell"]
    p_set = foamio.read_internal_field(src / "p", n)
    p_new = p_set - np.array(tj["p_hyd_settle"]) + np.array(tj["p_hyd_run"])
    zero = case / "0"
    shutil.rmtree(zero / "lagrangian", ignore_errors=True)
    shutil.move(str(src / "lagrangian"), str(zero / "lagrangian"))
    text = (zero / "p.run").read_text()
    lst = f"nonuniform List<scalar> {n}(" + " ".join(repr(float(v)) for v in p_new) + ")"
    (zero / "p").write_text(text.replace("P_INTERNAL_FROM_TILT", lst))
    shutil.copy(case / "constant" / "g.run", case / "constant" / "g")
    for _, p in times:
        shutil.rmtree(p)
    print(f"tilt.py: settled state of t = {t_s} s is the tilted run's t = 0")


def _num(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


if __name__ == "__main__":
    main(sys.argv[1])
