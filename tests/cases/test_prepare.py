"""cases/yade/prepare.py: the smoke preparation (a real YADE run, < 1 min) and bad input."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from immersed import bedio

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "cases" / "yade" / "prepare.py"
SMOKE_TARGETS = [0.58, 0.60]


def prepare(*args, timeout=600):
    return subprocess.run(["yade", "-n", "-x", str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def error_lines(p):
    return [l for l in p.stderr.splitlines() if l.startswith("prepare.py: error:")]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("prep") / "smoke"
    p = prepare("--profile", "smoke", "--out", out, "--nu0", *SMOKE_TARGETS, "--seed", 3)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out


def test_smoke_outputs(smoke):
    names = sorted(os.listdir(smoke))
    assert names == sorted([".lock", "removal_curve.parquet", "removal_curve.csv", "prepare.json", "packing_drop.parquet"]
                           + [f"{bedio.bed_stem(v)}.{e}" for v in SMOKE_TARGETS for e in ("parquet", "json")])


def test_removal_curve_decreases(smoke):
    c = pd.read_parquet(smoke / "removal_curve.parquet")
    nu = c["nu"].to_numpy()
    assert list(c["n_removed"]) == list(range(len(c)))
    assert nu[0] >= 0.595, nu[0]                    # dense frictionless packing (smoke: thin, wall-dominated)
    assert nu[-1] < min(SMOKE_TARGETS)
    assert nu[-1] < nu[0] - 0.03
    # overall decrease: a linear fit has a negative slope, at most small local rises
    assert np.polyfit(c["n_removed"], nu, 1)[0] < 0
    assert (np.diff(nu) < 0.01).all()
    pd.testing.assert_frame_equal(pd.read_csv(smoke / "removal_curve.csv"), c, check_dtype=False)


@pytest.mark.parametrize("nu0", SMOKE_TARGETS)
def test_smoke_bed(smoke, nu0):
    grains, meta = bedio.read_bed(smoke / f"{bedio.bed_stem(nu0)}.parquet")
    for k in bedio.REQUIRED_KEYS:
        assert k in meta
    d = meta["d_mean"]
    assert abs(meta["nu_0"] - nu0) <= 0.003
    assert bedio.bed_packing_fraction(grains, meta) == pytest.approx(meta["nu_0"], rel=1e-12)
    assert meta["N_fixed"] > 0 and meta["N_mobile"] > 50
    assert meta["seed"] == 3 and meta["code_version"]
    assert meta["preparation"]["profile"] == "smoke" and meta["preparation"]["kappa"] >= 1e4
    assert abs(meta["H_s"] - 6 * d) <= 0.5 * d + 1e-12
    assert meta["L_x"] == pytest.approx(4 * d) and meta["L_y"] == meta["L_x"]
    mob = grains[~grains.fixed]
    fix = grains[grains.fixed]
    # no mobile grain below the rough base (each one pokes above z_base; nearly all centres above)
    assert ((mob.z + mob.r) > meta["z_base"]).all()
    assert (mob.z > meta["z_base"]).mean() > 0.95
    assert meta["z_base"] == pytest.approx((fix.z + fix.r).max())
    assert (fix.z - fix.r).abs().max() < 1e-12      # base grains rest on the flat floor z = 0
    # flat surface: the top grain centres reach the surface within 1 d, nothing above it
    surf = meta["z_base"] + meta["H_s"]
    assert mob.z.max() <= surf + 1e-12 and surf - mob.z.max() <= d
    top = mob[mob.z > surf - d]
    assert len(top) >= 0.5 * meta["L_x"] ** 2 / d ** 2     # a full top layer, not a few grains
    # radii: uniform in [d_min, 1.33 d_min], mean d
    assert mob.r.min() >= meta["d_min"] / 2 - 1e-15 and mob.r.max() <= meta["d_max"] / 2 + 1e-15
    assert meta["d_max"] / meta["d_min"] == pytest.approx(1.33)
    # no deep overlaps (periodic minimum image), kappa >= 1e4 means overlaps < 1e-3 d
    xyz = grains[["x", "y", "z"]].to_numpy()
    dd = xyz[:, None, :] - xyz[None, :, :]
    dd[..., :2] -= meta["L_x"] * np.round(dd[..., :2] / meta["L_x"])
    dist = np.sqrt((dd ** 2).sum(-1))
    np.fill_diagonal(dist, np.inf)
    ov = grains.r.to_numpy()[:, None] + grains.r.to_numpy()[None, :] - dist
    assert ov.max() < 0.01 * d


def test_smoke_summary(smoke):
    s = json.loads((smoke / "prepare.json").read_text())
    assert s["profile"] == "smoke" and s["removals"] >= 3
    lo, hi = s["nu_range_reached"]
    assert lo < min(SMOKE_TARGETS) and hi > max(SMOKE_TARGETS)
    assert [b["nu_0_target"] for b in s["beds"]] == SMOKE_TARGETS


@pytest.mark.parametrize("args, word", [
    (["--profile", "nosuch"], "--profile"),
    (["--nu0", "0.70"], "--nu0"),
    (["--nu0", "0.40", "0.58"], "--nu0"),
    (["--seed", "-1"], "--seed"),
    (["--nu0", "abc"], "--nu0"),
    (["--set", "nosuch=1"], "--set"),
    (["--set", "margin_d=0.5"], "margin_d"),
    # 0.5704 would be written as bed_nu0.57 over the bed of 0.57 (names hold 3 decimals)
    (["--nu0", "0.57", "0.5704"], "--nu0 = 0.5704 has more than 3 decimals"),
    # 1e400 parses to inf: named as not finite (was a traceback, NaN to integer; d_mean blamed gamma_n)
    (["--set", "kn=1e400"], "kn = '1e400' must be a finite number"),
    (["--set", "d_mean=1e400"], "d_mean = '1e400' must be a finite number"),
])
def test_bad_input(tmp_path, args, word):
    out = tmp_path / "out"
    p = prepare("--profile", "smoke", "--out", out, *args, timeout=120)
    assert p.returncode != 0
    lines = error_lines(p)
    assert len(lines) == 1 and word in lines[0], p.stderr[-2000:]
    assert "allowed" in lines[0] or "must" in lines[0] or "invalid" in lines[0]
    assert not out.exists()


def test_missing_out_parent(tmp_path):
    out = tmp_path / "no" / "such" / "out"
    p = prepare("--profile", "smoke", "--out", out, timeout=120)
    assert p.returncode != 0
    lines = error_lines(p)
    assert len(lines) == 1 and "--out" in lines[0] and "does not exist" in lines[0]
    assert not (tmp_path / "no").exists()


def test_missing_out(tmp_path):
    p = prepare("--profile", "smoke", timeout=120)
    assert p.returncode != 0 and len(error_lines(p)) == 1 and "--out" in error_lines(p)[0]


@pytest.mark.slow
def test_unreached_target_writes_nothing(tmp_path):
    out = tmp_path / "out"
    p = prepare("--profile", "smoke", "--out", out, "--nu0", "0.58", "0.655")
    assert p.returncode != 0
    lines = error_lines(p)
    assert len(lines) == 1 and "--nu0 = 0.655 not reached" in lines[0], p.stderr[-2000:]
    assert not out.exists() or os.listdir(out) == []


def test_one_preparation_per_folder(tmp_path):
    """A second preparation into a folder another one is writing fails at once, naming the
    holder's pid, and leaves it alone (two workflows with --nolock deleted each other's beds)."""
    import fcntl
    import os
    out = tmp_path / "out"
    out.mkdir()
    with open(out / ".lock", "a+") as fh:          # what a running prepare.py holds
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        fh.write("4242")
        fh.flush()
        p = prepare("--profile", "smoke", "--out", out, timeout=120)
    lines = error_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "another process (pid 4242)" in lines[0], p.stderr[-1000:]
    assert os.listdir(out) == [".lock"]


def test_seed_whose_base_drew_too_dense(tmp_path):
    """The smoke profile's seed 4 drew its 16 base disks at an area fraction of 0.842 (beyond 2D
    jamming) and failed with 'base_area_fraction 0.8 too dense'; its base now keeps the area
    fraction within half a disk of 0.8 and the preparation works like every other seed's."""
    out = tmp_path / "out"
    p = prepare("--profile", "smoke", "--seed", "4", "--nu0", "0.60", "--out", out, "--quiet", timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    grains, meta = bedio.read_bed(out / f"{bedio.bed_stem(0.60)}.parquet")
    base = grains[grains.fixed]
    phi = (3.141592653589793 * base.r ** 2).sum() / (meta["L_x"] * meta["L_y"])
    assert abs(phi - 0.8) <= 0.5 * 3.141592653589793 * (base.r ** 2).mean() / (meta["L_x"] * meta["L_y"]) + 1e-12
