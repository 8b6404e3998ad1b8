"""Between the two DPMFoam stages of Allrun: give each injected parcel its bed grain's
diameter and density, zero its velocity, and make the result the cloud at t = 0.

    python3 setgrains.py CASE

manualInjection (stage `inject`) gives every parcel the same diameter and density. This
script reads constant/grains.csv (the bed's grains in injection order: id, x, y, z, r,
fixed, rho; optional ux, uy, uz initial velocities), matches each parcel to its grain by origId (injection order) and checks the
match by position, rewrites d, rho, U, angularMomentum in the injection time folder and
moves that cloud to 0/lagrangian (the `run` stage reads it there). Writes
constant/parcels.csv (origId -> bed id) for the converter.
"""
import csv
import shutil
import sys
from pathlib import Path

import numpy as np

from immersed import foamio


def die(msg):
    print(f"setgrains.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def main(case):
    case = Path(case)
    with open(case / "constant" / "grains.csv") as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    times = [p for p in case.iterdir() if p.is_dir() and _is_time(p.name) and float(p.name) > 0]
    if len(times) != 1:
        die(f"expected one injection time folder in {case}, found {[p.name for p in times]}")
    src = times[0] / "lagrangian" / "kinematicCloud"
    if not src.is_dir():
        die(f"no cloud in {src}: the injection stage injected nothing")
    orig = foamio.read_lagrangian_field(src / "origId").astype(int)
    pos = foamio.read_positions(src / "positions")
    if len(orig) != n or sorted(orig) != list(range(n)):
        die(f"{len(orig)} parcels injected (origId {sorted(orig)[:5]}...) for {n} grains: some grains were "
            "not injected (outside the mesh?)")
    g = np.array([[float(r[k]) for k in ("x", "y", "z", "r", "rho")] for r in rows])
    gi = g[orig]
    err = np.abs(pos - gi[:, :3]).max()
    tol = 1e-6 * gi[:, 3].min()          # case length unit; a grain radius is r
    if err > tol:
        die(f"parcel positions differ from their grains by {err:.3g} (> 1e-6 r_min = {tol:.3g}, case units): "
            "injection order changed")
    loc = times[0].name
    foamio.write_lagrangian_field(src / "d", "scalarField", "d", 2 * gi[:, 3], loc)
    foamio.write_lagrangian_field(src / "dTarget", "scalarField", "dTarget", 2 * gi[:, 3], loc)
    foamio.write_lagrangian_field(src / "rho", "scalarField", "rho", gi[:, 4], loc)
    zero = np.zeros((n, 3))
    if all(k in rows[0] for k in ("ux", "uy", "uz")):     # optional initial velocities (tests)
        u0 = np.array([[float(r[k]) for k in ("ux", "uy", "uz")] for r in rows])[orig]
        foamio.write_lagrangian_field(src / "U", "vectorField", "U", u0, loc)
    for name in (("angularMomentum", "f", "torque", "UTurb") if "ux" in rows[0] else
                 ("U", "angularMomentum", "f", "torque", "UTurb")):
        if (src / name).exists():
            foamio.write_lagrangian_field(src / name, "vectorField", name, zero, loc)
    dst = case / "0" / "lagrangian"
    if dst.exists():
        shutil.rmtree(dst)
    dst.mkdir(parents=True)
    shutil.move(str(src), str(dst / "kinematicCloud"))
    shutil.rmtree(times[0])
    with open(case / "constant" / "parcels.csv", "w") as f:
        f.write("origId,id,fixed\n")
        for k in range(n):
            f.write(f"{k},{rows[k]['id']},{rows[k]['fixed']}\n")
    print(f"setgrains.py: {n} parcels set ({sum(r['fixed'] == '1' for r in rows)} fixed), cloud moved to 0/lagrangian")


def _is_time(name):
    try:
        float(name)
        return True
    except ValueError:
        return False


if __name__ == "__main__":
    if len(sys.argv) != 2:
        die("usage: setgrains.py CASE")
    main(sys.argv[1])
