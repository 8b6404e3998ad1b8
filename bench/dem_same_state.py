"""The same bed, dry, from the same state, in both DEM backends: do the contact law and the
integrator make the two codes' grains move differently? A granular bed is chaotic, so the two
codes' trajectories part after a few milliseconds whatever they do; compare their difference
with the spread that a perturbation of k_n by 1e-10 gives inside one code (--kn).

    containers/run python3 bench/dem_same_state.py BED.parquet [--theta 26] [--t-end 0.06] [--kn KN] [--csv OUT]

Both backends: the campaign profile's linear spring-dashpot law (kn, kt = kt_over_kn kn,
gamma_n, gamma_t, mu_s; YADE ViscElMat + Law2_ScGeom_ViscElPhys_Basic, LIGGGHTS pair gran
hooke/stiffness with absolute damping, tangential history and limitForce, as the two
avalanche drivers set them), dt_dem, the buoyant weight tilted by theta, grains at rest at
t = 0 with no contact history, fixed base grains fixed, periodic in x and y. Use a bed at
rest under that law (records/paper/beds_seed1_yade_t0/). Prints, every 2 ms, the mobile
grains' centre-of-mass velocity v_x in both codes and their ratio, then one JSON line."""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from immersed import bedio, liggghtsinput, runparams  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("bed")
ap.add_argument("--theta", type=float, default=26.0)
ap.add_argument("--t-end", type=float, default=0.06)
ap.add_argument("--kn", type=float, default=None, help="normal stiffness [N/m] (default: the profile's)")
ap.add_argument("--csv", help="also write t, v_x YADE, v_x LIGGGHTS [SI] to this file")
a = ap.parse_args()
sets = [f"kn={a.kn!r}"] if a.kn else []
P = runparams.load("campaign", sets, lambda m: sys.exit(f"dem_same_state.py: error: {m}"))
bed, meta = bedio.read_bed(a.bed)
dt, every = P["dt_dem"], 500
nsteps = int(round(a.t_end / dt))
th = math.radians(a.theta)
geff = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
tmp = Path(tempfile.mkdtemp())
env = dict(os.environ, OMP_NUM_THREADS="1")

y = subprocess.run(["yade", "-j", "1", "-n", "-x", str(ROOT / "bench" / "yade_dem_same_state.py"), a.bed,
                    repr(a.theta), repr(a.t_end), str(every), str(tmp / "yade.csv")] + ([repr(a.kn)] if a.kn else []),
                   capture_output=True, text=True, env=env)
if y.returncode != 0:
    sys.exit("dem_same_state.py: error: yade: " + (y.stderr or y.stdout)[-800:])

d = meta["d_mean"]
(tmp / "bed.data").write_text(liggghtsinput.data_file(bed, meta, P["rho_s"], float(bed.z.max()) + 20 * d,
                                                      "dem_same_state"))
(tmp / "in.dry").write_text(f"""{liggghtsinput.SETUP}{liggghtsinput.READ_BED}{liggghtsinput.groups_and_neighbour(d)}{liggghtsinput.contact_law(P)}timestep {dt!r}
fix integr mobile nve/sphere
fix grav all gravity {geff!r} vector {math.sin(th)!r} 0 {-math.cos(th)!r}
variable t equal time
variable vx equal vcm(mobile,x)
variable vz equal vcm(mobile,z)
fix out all print {every} "${{t}} ${{vx}} ${{vz}}" file liggghts.txt screen no
run {nsteps}
""")
g = subprocess.run([str(ROOT / "build" / "bin" / "liggghts-lbm"), "-in", "in.dry", "-log", "none"], cwd=tmp,
                   capture_output=True, text=True, env=env)
if g.returncode != 0 or "ERROR" in g.stdout:
    sys.exit("dem_same_state.py: error: liggghts: " + g.stdout[-800:])

ry = np.loadtxt(tmp / "yade.csv", skiprows=1)
rl = np.loadtxt(tmp / "liggghts.txt", comments="#")
ty, vy = ry[:, 0], ry[:, 1]
vl = np.interp(ty, np.r_[0.0, rl[:, 0]], np.r_[0.0, rl[:, 1]])   # fix print starts at step `every`; at rest at t = 0
print(f"{'t [ms]':>7} {'v_x YADE [mm/s]':>16} {'v_x LIGGGHTS':>13} {'ratio L/Y':>9}")
for k in range(0, len(ty), max(1, int(round(0.002 / (every * dt))))):
    print(f"{1e3 * ty[k]:7.1f} {1e3 * vy[k]:16.4f} {1e3 * vl[k]:13.4f} {vl[k] / vy[k] if vy[k] else float('nan'):9.3f}")
if a.csv:
    np.savetxt(a.csv, np.column_stack([ty, vy, vl]), header="t vx_yade vx_liggghts", comments="", delimiter=",")
ky, kl = int(np.argmax(vy)), int(np.argmax(vl))
print(json.dumps({"bed": a.bed, "theta_deg": a.theta, "kn": P["kn"], "t_end": a.t_end,
                  "max_vx_yade": float(vy[ky]), "t_max_yade": float(ty[ky]),
                  "max_vx_liggghts": float(vl[kl]), "t_max_liggghts": float(ty[kl]),
                  "disp_yade": float(np.trapezoid(vy, ty)), "disp_liggghts": float(np.trapezoid(vl, ty))}))
