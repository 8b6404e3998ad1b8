"""fix lbm/fluid against the YADE engine and the core alone: one sphere settling in a
fully periodic fluid box (tests/yade/yade_settling.py: same lattice, sphere, fluid, 10 DEM
steps per fluid step, Hasimoto body force on the fluid so the total momentum stays zero)
reaches the same terminal velocity in LIGGGHTS within 1%. Both DEM codes hold the force
over the substeps and add buoyancy the same way; they differ only in the integrator
(velocity Verlet vs leapfrog), an O(dt) effect on the transient and none on the plateau."""
import json
import math
import re
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
dx, a, eta, rho_f, rho_s, g = 1e-4, 4e-4, 0.025, 1000.0, 2600.0, 9.81
n = 16
dt_lbm = rho_f * dx * dx / (3 * eta)    # tau = 1.5
N_FLUID = 400

INPUT = """
atom_style granular
atom_modify map array sort 0 0.0
boundary p p p
newton off
communicate single vel yes
units si
region box block 0 {L} 0 {L} 0 {L} units box
create_box 1 box
neighbor {dx} bin
create_atoms 1 single {c} {c} {c} units box
set atom 1 diameter {d} density {rho_s}
fix integr all nve/sphere
fix grav all gravity {g} vector 0 0 -1
fix fl all lbm/fluid dx {dx} z_bottom 0 z_top {L} top periodic bottom periodic rho {rho_f} eta {eta} &
    fluid_accel 0 0 {fa} substeps 10 interpolated yes
timestep {dt}
variable vz equal vz[1]
fix pr all print 10 "VZ ${{vz}}" screen yes
thermo_style custom step f_fl[7] f_fl[9] f_fl[10]
thermo 1000
run {nsteps}
"""


def test_settling_sphere_matches_yade_and_core(run_liggghts):
    w_buoy = (rho_s - rho_f) * 4 / 3 * math.pi * a**3 * g
    fa = w_buoy / (rho_f * (n**3 * dx**3 - 4 / 3 * math.pi * a**3))
    p = run_liggghts(INPUT.format(L=n * dx, dx=dx, c=8 * dx, d=2 * a, rho_s=rho_s, g=g, rho_f=rho_f, eta=eta, fa=fa,
                                  dt=dt_lbm / 10, nsteps=10 * N_FLUID))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    vz = np.array([float(v) for v in re.findall(r"^VZ (\S+)", p.stdout, re.M)])
    assert len(vz) == N_FLUID
    row = re.findall(r"^\s+%d\s+(\S+)\s+(\S+)\s+(\S+)" % (10 * N_FLUID), p.stdout, re.M)[-1]
    assert float(row[0]) == N_FLUID + 1 and abs(float(row[1]) - 1.5) < 1e-12
    vt_l = vz[int(0.8 * N_FLUID):].mean()
    assert abs(vz[-1] - vz[-80]) < 5e-3 * abs(vt_l)          # a plateau, not still accelerating

    y = subprocess.run(["yade", "-n", "-x", str(ROOT / "tests" / "yade" / "yade_settling.py"), str(N_FLUID)],
                       capture_output=True, text=True, errors="replace", timeout=600)
    lines = [l for l in y.stdout.splitlines() if l.startswith("RESULT ")]
    assert y.returncode == 0 and lines, y.stdout[-2000:] + y.stderr[-2000:]
    r = json.loads(lines[-1][7:])
    vt_y, vt_c = r["vt_yade"], r["vt_core"]
    assert vt_l < 0
    assert abs(vt_l - vt_y) <= 0.01 * abs(vt_y), (vt_l, vt_y)
    assert abs(vt_l - vt_c) <= 0.01 * abs(vt_c), (vt_l, vt_c)
    print(f"terminal velocity: liggghts {vt_l:.6g}, yade {vt_y:.6g}, core {vt_c:.6g} m/s")
