"""docs/physics.md section 2's two-grain head-on check for the OpenFOAM contact law (pairSpringSliderDashpot,
b = 1, parameters from the driver): contact duration and restitution of two mean grains
against the linear spring-dashpot values for their reduced mass. v1912's damping is
eta_N = alpha sqrt(M k_N) delta^(1/4), matched to gamma_n at delta_ref; the impact speed
is chosen so that the largest overlap is delta_ref."""
import csv
import json
import math
import subprocess

import numpy as np

from of_helpers import D, ROOT, avalanche, needs_openfoam, write_bed

from immersed import foamio


def test_head_on_pair(tmp_path):
    needs_openfoam()
    L, r = 4 * D, D / 2
    gap = 2e-9                                                     # [m] between the surfaces at t = 0
    rows = [(0.5 * D, 0.5 * D, r, r, 1), (2 * D - r - gap / 2, 2 * D, 3 * D, r, 0),
            (2 * D + r + gap / 2, 2 * D, 3 * D, r, 0)]
    bed = write_bed(tmp_path, "bed_pair", rows, L, z_base=D, H_s=2.5 * D)
    out = tmp_path / "run"
    p = avalanche("--bed", bed, "--profile", "smoke", "--theta", 0, "--out", out, "--set", "t_end=5e-5",
                  "--set", "sample_grains=5e-5", "--set", "sample_fluid=5e-5")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    run = json.loads((out / "run.json").read_text())
    P, cm = run["parameters"], run["derived"]["contact_model"]
    ell, dt = cm["length_unit_m"], run["derived"]["dt_DEM"]
    kn, gam = P["kn"], P["gamma_n"]
    M = P["rho_s"] * math.pi * D ** 3 / 6 / 2
    v_rel = cm["delta_ref_m"] / math.sqrt(M / kn)                  # largest overlap ~ delta_ref
    # rerun the same case with the grains approaching at +-v_rel/2, written every 2 steps
    case = out / "case"
    with open(case / "constant" / "grains.csv") as f:
        g = list(csv.DictReader(f))
    for row, u in zip(g, (0.0, v_rel / 2 / ell, -v_rel / 2 / ell)):
        row.update(ux=repr(u), uy="0.0", uz="0.0")
    with open(case / "constant" / "grains.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(g[0]))
        w.writeheader()
        w.writerows(g)
    cd = (case / "system" / "controlDict.run").read_text()
    import re
    cd = re.sub(r"writeInterval\s+\d+;", "writeInterval   2;", cd)
    cd = re.sub(r"endTime\s+[^;]+;", f"endTime         {60e-6!r};", cd)
    (case / "system" / "controlDict.run").write_text(cd)
    q = subprocess.run(["sh", str(case / "Allrun")], capture_output=True, text=True, timeout=600)
    assert q.returncode == 0, q.stderr
    ts, x1, x2, u1, u2 = [], [], [], [], []
    for d in sorted((p for p in case.iterdir() if re.fullmatch(r"[0-9.e-]+", p.name)), key=lambda p: float(p.name)):
        cl = d / "lagrangian" / "kinematicCloud"
        if not (cl / "origId").exists():
            continue
        o = np.argsort(foamio.read_lagrangian_field(cl / "origId"))
        pos = foamio.read_positions(cl / "positions")[o] * ell
        U = foamio.read_lagrangian_field(cl / "U")[o] * ell
        ts.append(float(d.name)), x1.append(pos[1, 0]), x2.append(pos[2, 0]), u1.append(U[1, 0]), u2.append(U[2, 0])
    ts, x1, x2, u1, u2 = map(np.array, (ts, x1, x2, u1, u2))
    overlap = 2 * r - (x2 - x1)
    touching = ts[overlap > 0]
    assert len(touching) > 5, "the grains never touched"
    t_contact = touching.max() - touching.min() + 2 * dt           # sampled every 2 steps
    e = (u2[-1] - u1[-1]) / v_rel                                  # separation / approach speed
    # linear spring-dashpot, reduced mass M (docs/physics.md section 2)
    w0 = math.sqrt(kn / M)
    zeta = gam / (2 * math.sqrt(kn * M))
    t_lin = math.pi / (w0 * math.sqrt(1 - zeta ** 2))
    e_lin = math.exp(-zeta * w0 * t_lin)
    print(f"head-on: t_c = {t_contact:.4g} s (linear {t_lin:.4g}), e = {e:.4f} (linear {e_lin:.4f}), "
          f"max overlap {overlap.max():.3g} m (delta_ref {cm['delta_ref_m']:.3g})")
    # k_N = kn exactly for two mean grains; the damping differs (delta^(1/4), no tension
    # clipping) and shifts t_c through sqrt(1 - zeta^2) (zeta = 0.6: 20 %): 25 % band
    assert abs(t_contact / t_lin - 1) < 0.25, (t_contact, t_lin)
    assert 0 < e < 1
