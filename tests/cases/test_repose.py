"""Dry tilting test (cases/yade/repose.py) against a known answer.

One sphere of radius R resting in the pocket of three fixed touching spheres of radius R
(an equilateral triangle, one edge perpendicular to the downhill direction x). It stays
while gravity lies inside the cone of the three contact normals and rolls out over the
downhill edge when the tilt exceeds the angle between the vertical and the plane of the
two downhill normals: tan(alpha) = (R/sqrt(3)) / (2R sqrt(2/3)) = 1/(2 sqrt(2)),
alpha = 19.47 deg, independent of friction and stiffness (purely geometric). With steps
of 1 deg from 17 deg the script must find the bracket [19, 20] deg: theta_r = 19.5 +- 0.5
deg, which contains alpha. A one-step miss (either side) fails the test. Resolution: an
angle delta above alpha is seen as flow within the hold t_h when the ball's speed
~ (5/7) g delta t_h exceeds v_flow = 0.01 sqrt(g d) = 1e-3 m/s: delta >= 0.08 deg for
t_h = 0.1 s (measured: 19.5 deg, 0.03 deg above alpha, looks at rest with t_h = 0.03 s).
"""
import json
import math
import subprocess
from pathlib import Path

from immersed import bedio
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "cases" / "yade" / "repose.py"


def pocket_bed(folder):
    R, L = 5e-4, 8e-3
    cx, cy = L / 2, L / 2
    h = 2 * R * math.sqrt(2 / 3)
    base = [(cx + R / math.sqrt(3), cy - R), (cx + R / math.sqrt(3), cy + R), (cx - 2 * R / math.sqrt(3), cy)]
    rows = [dict(id=i, x=x, y=y, z=R, r=R, fixed=True) for i, (x, y) in enumerate(base)]
    rows.append(dict(id=3, x=cx, y=cy, z=R + h, r=R, fixed=False))
    meta = dict(L_x=L, L_y=L, z_base=2 * R, H_s=3 * R, nu_0=0.0, N_mobile=1, N_fixed=3, d_mean=2 * R, seed=0,
                preparation={"test": "sphere in a pocket of three"}, code_version="test")
    import pandas as pd
    df = pd.DataFrame(rows)
    meta["nu_0"] = bedio.bed_packing_fraction(df, meta)
    return bedio.write_bed(folder, "bed_pocket", df, meta)[0]


def run(args):
    return subprocess.run(["yade", "-n", "-x", str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          errors="replace", timeout=600)


def test_sphere_in_pocket_rolls_out_at_the_geometric_angle(tmp_path):
    bed = pocket_bed(tmp_path)
    alpha = math.degrees(math.atan(1 / (2 * math.sqrt(2))))
    p = run(["--bed", bed, "--profile", "smoke", "--out", tmp_path / "rep", "--set", "repose_start_deg=17",
             "--set", "repose_step_deg=1", "--set", "repose_hold_s=0.1"])
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    res = json.loads((tmp_path / "rep" / "repose.json").read_text())
    assert res["theta_rest_deg"] <= alpha <= res["theta_flow_deg"], (alpha, res["theta_rest_deg"], res["theta_flow_deg"])
    assert abs(res["theta_r_deg"] - alpha) <= res["theta_r_err_deg"]
    assert res["theta_flow_deg"] - res["theta_rest_deg"] == 1.0


def test_bad_tilting_parameters_write_nothing(tmp_path):
    bed = pocket_bed(tmp_path)
    p = run(["--bed", bed, "--out", tmp_path / "rep", "--set", "repose_start_deg=30", "--set", "repose_max_deg=20"])
    assert p.returncode != 0 and "repose_max_deg = 20" in p.stderr and "must be >" in p.stderr
    p = run(["--bed", bed, "--out", tmp_path / "rep", "--set", "repose_step_deg=0"])
    assert p.returncode != 0 and "repose_step_deg = 0" in p.stderr
    p = run(["--bed", tmp_path / "nope.parquet", "--out", tmp_path / "rep"])
    assert p.returncode != 0 and "no such bed file" in p.stderr
    assert not (tmp_path / "rep").exists()


def test_pocket_stop_angle_fields(tmp_path):
    """The stop-angle protocol's contract on the pocket: after the ball rolls out (start angle
    19.5 deg) it rolls on the base, so whether and where it stops is not the test; the result
    must either be a bracket below the developed angle (theta_r from the stop angle) or a
    null stop angle with the reason, theta_r then the start angle."""
    bed = pocket_bed(tmp_path)
    p = run(["--bed", bed, "--profile", "smoke", "--out", tmp_path / "rep", "--set", "repose_start_deg=17",
             "--set", "repose_hold_s=0.05", "--set", "repose_stop_develop_s=0.05", "--set", "repose_stop_min_deg=10"])
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    res = json.loads((tmp_path / "rep" / "repose.json").read_text())
    assert res["theta_start_deg"] == 19.5 and res["stop_history"]
    if res["theta_stop_deg"] is None:
        assert res["stop_note"] and res["theta_r_from"] == "start" and res["theta_r_deg"] == 19.5
    else:
        assert res["theta_r_from"] == "stop" and res["theta_r_deg"] == res["theta_stop_deg"]
        assert res["theta_stopped_deg"] < res["theta_still_flowing_deg"] <= 19.5 + 2.0 + 1e-9
    p = run(["--bed", bed, "--profile", "smoke", "--out", tmp_path / "rep2", "--set", "repose_start_deg=17",
             "--set", "repose_stop=false"])
    res = json.loads((tmp_path / "rep2" / "repose.json").read_text())
    assert res["theta_stop_deg"] is None and res["stop_note"] == "repose_stop is false"
    assert res["theta_r_deg"] == res["theta_start_deg"] == 19.5 and res["stop_history"] == []


@pytest.mark.slow
def test_granular_bed_stops_below_its_start_angle(tmp_path):
    """A prepared smoke bed (nu_0 0.60, seed 3) tilted until it flows, the flow developed 2 deg
    above, then lowered: it stops (a stop angle is measured), at an angle below its start angle
    (the hysteresis of frictional grains: a bed at rest holds a steeper slope than a flow needs)
    and above 10 deg (mu_s = 0.4 spheres without rolling resistance flow down to ~20 deg)."""
    prep = subprocess.run(["yade", "-n", "-x", str(ROOT / "cases" / "yade" / "prepare.py"), "--profile", "smoke",
                           "--out", tmp_path / "beds", "--nu0", "0.60", "--seed", "3"],
                          capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert prep.returncode == 0, prep.stderr[-2000:]
    bed = tmp_path / "beds" / f"{bedio.bed_stem(0.60)}.parquet"
    p = run(["--bed", bed, "--profile", "smoke", "--out", tmp_path / "rep", "--set", "repose_start_deg=16"])
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    res = json.loads((tmp_path / "rep" / "repose.json").read_text())
    assert res["theta_stop_deg"] is not None, res["stop_note"]
    assert 10.0 < res["theta_stop_deg"] < res["theta_start_deg"], (res["theta_stop_deg"], res["theta_start_deg"])
    assert res["theta_r_deg"] == res["theta_stop_deg"]
