"""DEM-only checks, the same inputs in both backends (issue 6): YADE with ViscElMat as
cases/yade/avalanche.py sets it, LIGGGHTS with pair gran hooke/stiffness, absolute damping,
tangential history, friction 0.4, limitForce (no tension: docs/physics.md section 2, as YADE's law).
1. Head-on collision of two equal grains: contact duration and restitution against the
   analytic clamped linear spring-dashpot for the reduced mass m/2 (dem_law.head_on),
   both within 1%. dt = 1e-8 s resolves the ~19 us contact in ~1900 steps (the counted
   duration has a +-1 step = 0.05% granularity; integrator error (w dt)^2 ~ 3e-6).
2. A grain that cannot rotate, launched at v0 along a flat base under gravity, stops at
   v0^2/(2 mu g) (Coulomb), both within 1%. The tangential spring adds at most
   mu m g / kt = 2e-10 m of elastic travel; dt = 1e-6 s (the smoke DEM step)."""
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
import dem_law as L

BIN = HERE.parents[1] / "build" / "bin" / "liggghts-lbm"
V0_COLL, V0_SLIDE = 0.1, 0.05

LAW = f"""
fix m1 all property/global kn peratomtypepair 1 {L.KN}
fix m2 all property/global kt peratomtypepair 1 {L.KT}
fix m3 all property/global gamman_abs peratomtypepair 1 {L.GAMMA_N}
fix m4 all property/global gammat_abs peratomtypepair 1 {L.GAMMA_T}
fix m5 all property/global coefficientFriction peratomtypepair 1 {L.MU}
pair_style gran model hooke/stiffness tangential history absolute_damping on limitForce on
pair_coeff * *
"""
HEAD = """
atom_style granular
atom_modify map array sort 0 0.0
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.005 0.005 -0.005 0.005 -0.005 0.005 units box
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
"""


def liggghts(text, tmp_path):
    (tmp_path / "in.dem").write_text(text)
    p = subprocess.run([str(BIN), "-in", "in.dem"], cwd=tmp_path, capture_output=True, text=True, errors="replace",
                       timeout=300)
    assert p.returncode == 0 and "ERROR" not in p.stdout, p.stdout[-3000:] + p.stderr[-2000:]
    return p.stdout


def yade(case, v0):
    # this folder first on the script's PYTHONPATH: YADE does not put a script's folder on sys.path
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run(["yade", "-n", "-x", str(HERE / "yade_dem.py"), case, str(v0)], capture_output=True, text=True,
                       errors="replace", timeout=600, env=env)
    lines = [l for l in p.stdout.splitlines() if l.startswith("RESULT ")]
    assert p.returncode == 0 and lines, p.stdout[-3000:] + p.stderr[-3000:]
    return json.loads(lines[-1][7:])


def liggghts_collision(tmp_path):
    r, dt = L.D / 2, 1e-8
    gap0 = 1e-6
    out = liggghts(HEAD + LAW + f"""
create_atoms 1 single {-r - gap0 / 2} 0 0 units box
create_atoms 1 single {r + gap0 / 2} 0 0 units box
set atom 1 diameter {L.D} density {L.RHO_S} vx {V0_COLL / 2}
set atom 2 diameter {L.D} density {L.RHO_S} vx {-V0_COLL / 2}
fix integr all nve/sphere
timestep {dt}
variable gap equal x[2]-x[1]-{L.D}
variable vrel equal vx[2]-vx[1]
fix pr all print 1 "G ${{gap}} ${{vrel}}" screen yes
run 4000
""", tmp_path)
    rows = [tuple(map(float, m)) for m in re.findall(r"^G (\S+) (\S+)$", out, re.M)]
    assert len(rows) == 4000
    return {"duration": sum(1 for g, _ in rows if g < 0) * dt, "restitution": rows[-1][1] / V0_COLL}


def liggghts_sliding(tmp_path):
    r = L.D / 2
    out = liggghts(HEAD + LAW + f"""
fix wall all wall/gran model hooke/stiffness tangential history primitive type 1 zplane 0.0 absolute_damping on limitForce on
create_atoms 1 single 0 0 {r - L.MASS * L.G / L.KN} units box
set atom 1 diameter {L.D} density {L.RHO_S} vx {V0_SLIDE}
fix integr all nve
fix grav all gravity {L.G} vector 0 0 -1
timestep 1e-6
run 20000
variable x equal x[1]
variable vx equal vx[1]
variable wy equal omegay[1]
print "END ${{x}} ${{vx}} ${{wy}}"
""", tmp_path)
    x, vx, wy = map(float, re.search(r"^END (\S+) (\S+) (\S+)", out, re.M).groups())
    assert wy == 0.0           # fix nve: no rotation, as YADE's blockedDOFs XYZ
    return {"x_stop": x, "v_end": vx}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    t = tmp_path_factory.mktemp("dem")
    (t / "c").mkdir()
    (t / "s").mkdir()
    return {"yade": {"collision": yade("collision", V0_COLL), "sliding": yade("sliding", V0_SLIDE)},
            "liggghts": {"collision": liggghts_collision(t / "c"), "sliding": liggghts_sliding(t / "s")}}


@pytest.mark.parametrize("backend", ["yade", "liggghts"])
def test_head_on_collision(results, backend):
    tc, e = L.head_on(L.MASS / 2)
    r = results[backend]["collision"]
    print(f"{backend}: duration {r['duration']:.6g} s (analytic {tc:.6g}), restitution {r['restitution']:.5f} "
          f"(analytic {e:.5f})")
    assert abs(r["duration"] - tc) <= 0.01 * tc, (r, tc)
    assert abs(r["restitution"] - e) <= 0.01 * e, (r, e)


@pytest.mark.parametrize("backend", ["yade", "liggghts"])
def test_sliding_grain_stops_where_coulomb_says(results, backend):
    s = L.sliding_stop(V0_SLIDE)
    r = results[backend]["sliding"]
    print(f"{backend}: stops at {r['x_stop']:.6g} m (Coulomb {s:.6g} m), v_end {r['v_end']:.3g} m/s")
    assert abs(r["v_end"]) < 1e-3 * V0_SLIDE
    assert abs(r["x_stop"] - s) <= 0.01 * s, (r, s)


def test_backends_agree(results):
    y, g = results["yade"], results["liggghts"]
    for case, key in (("collision", "duration"), ("collision", "restitution"), ("sliding", "x_stop")):
        assert abs(y[case][key] - g[case][key]) <= 0.01 * abs(y[case][key]), (case, key, y[case], g[case])
