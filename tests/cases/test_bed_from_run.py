"""cases/yade/bed_from_run.py: a run's grains at one sampled time as a bed file. Checks the
snapshot's geometry against values computed independently here (wrapped coordinates, the new
H_s, the packing fraction of the dilated bed from the exact slab volumes), the choice of the
sample, and that bad input names the problem and writes nothing."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from immersed import bedio
from immersed.bed_from_run import snapshot_bed
from test_bedio import make_bed

SCRIPT = str(Path(__file__).resolve().parents[2] / "cases" / "yade" / "bed_from_run.py")


def fake_run(tmp_path, times=(0.0, 0.1, 0.2), lift=2e-5, shift=1.5e-3):
    """A run folder: the bed's grains sampled at `times`, the mobile ones moving in +x by
    `shift` per 0.1 s (out of the cell: the run does not wrap) and rising by `lift` (dilation)."""
    df, meta = make_bed()
    (tmp_path / "bed").mkdir()
    bed, bedj = bedio.write_bed(tmp_path / "bed", "bed_nu0.60", df, meta)
    rows = []
    for t in times:
        s = df.copy()
        mob = ~s["fixed"]
        s.loc[mob, "x"] += shift * t / 0.1
        s.loc[mob, "z"] += lift * t / 0.1
        s["t"] = t
        for c in ("vx", "vy", "vz", "wx", "wy", "wz"):
            s[c] = 0.0
        rows.append(s)
    run = tmp_path / "run"
    run.mkdir()
    pd.concat(rows, ignore_index=True).to_parquet(run / "grains.parquet", index=False)
    (run / "run.json").write_text(json.dumps({"status": "done", "bed": str(bed)}))
    return run, df, meta


def test_snapshot_geometry(tmp_path):
    run, df, meta = fake_run(tmp_path)
    g = pd.read_parquet(run / "grains.parquet")
    table, m = snapshot_bed(g, meta)                       # the last sample, t = 0.2 s
    assert m["source_run"]["t"] == 0.2
    mob = ~df["fixed"].to_numpy()
    x_expect = np.where(mob, df["x"] + 3e-3, df["x"]) % meta["L_x"]
    np.testing.assert_allclose(table["x"], x_expect, rtol=0, atol=1e-15)
    assert ((table["x"] >= 0) & (table["x"] < meta["L_x"])).all()
    z = np.where(mob, df["z"] + 4e-5, df["z"])
    assert m["H_s"] == pytest.approx(z[mob].max() - meta["z_base"], rel=1e-14)
    # packing fraction of the dilated bed, computed here from the sphere-slab volumes
    zm, rm = z[mob], df["r"].to_numpy()[mob]
    h = m["H_s"]
    vol = sum(bedio.sphere_slab_volume(zi, ri, meta["z_base"], meta["z_base"] + h) for zi, ri in zip(zm, rm))
    assert m["nu_0"] == pytest.approx(vol / (meta["L_x"] * meta["L_y"] * h), rel=1e-12)
    assert m["preparation"] == meta["preparation"]


def test_snapshot_nearest_sample_and_range(tmp_path):
    run, df, meta = fake_run(tmp_path)
    g = pd.read_parquet(run / "grains.parquet")
    assert snapshot_bed(g, meta, t=0.09)[1]["source_run"]["t"] == 0.1
    assert snapshot_bed(g, meta, t=0.0)[1]["H_s"] == pytest.approx(meta["H_s"] - 1e-5, rel=1e-12)
    with pytest.raises(ValueError, match=r"--t = 0.5 s is outside the sampled range"):
        snapshot_bed(g, meta, t=0.5)
    with pytest.raises(ValueError, match="grains at t = 0.2 s: 13 grains, the bed has 14"):
        snapshot_bed(g[g["id"] != 5], meta)


def run_cli(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def test_cli_writes_a_bed_that_reads_back(tmp_path):
    run, df, meta = fake_run(tmp_path)
    p = run_cli(str(run), "--out", str(tmp_path / "out"), "--t", "0.1")
    assert p.returncode == 0, p.stderr
    t2, m2 = bedio.read_bed(tmp_path / "out" / "bed_run_t0.100.json")   # check_bed passes
    assert m2["source_run"]["t"] == 0.1 and m2["source_run"]["bed"].endswith("bed_nu0.60.parquet")
    assert math.isclose(m2["H_s"], meta["H_s"] - 1e-5 + 2e-5, rel_tol=1e-12)


@pytest.mark.parametrize("case", ["no_grains", "bad_t", "no_bed"])
def test_cli_bad_input_writes_nothing(tmp_path, case):
    run, df, meta = fake_run(tmp_path)
    args = [str(run), "--out", str(tmp_path / "out")]
    if case == "no_grains":
        (run / "grains.parquet").unlink()
        msg = "grains.parquet not found"
    elif case == "bad_t":
        args += ["--t", "-1"]
        msg = "--t = -1.0 s is outside the sampled range"
    else:
        args += ["--bed", str(tmp_path / "missing.parquet")]
        msg = "missing"
    p = run_cli(*args)
    assert p.returncode == 2
    assert msg in p.stderr and p.stderr.startswith("bed_from_run.py: error:")
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_keep_geometry_keeps_the_slab_of_the_bed(tmp_path):
    """--keep-geometry (a t = 0 state for another backend): H_s and z_surface of the original
    bed, so that the fluid domain (its height follows H_s) is the run's; nu_0 the packing
    fraction of the snapshot's grains in that slab (check_bed holds it to its grains). The
    likely mistake, the snapshot's own H_s, would move H_s here by 1e-5 m (the t = 0 sample
    is 1e-5 m below the bed's top)."""
    run, df, meta = fake_run(tmp_path)
    p = run_cli(str(run), "--out", str(tmp_path / "out"), "--t", "0", "--keep-geometry", "--stem", "b")
    assert p.returncode == 0, p.stderr
    t2, m2 = bedio.read_bed(tmp_path / "out" / "b.json")
    assert m2["H_s"] == meta["H_s"] and m2.get("z_surface") == meta.get("z_surface")
    assert m2["source_run"]["geometry"] == "kept"
    mob = ~df["fixed"].to_numpy()
    vol = sum(bedio.sphere_slab_volume(z, r, meta["z_base"], meta["z_base"] + meta["H_s"])
              for z, r in zip(df["z"].to_numpy()[mob], df["r"].to_numpy()[mob]))
    assert m2["nu_0"] == pytest.approx(vol / (meta["L_x"] * meta["L_y"] * meta["H_s"]), rel=1e-12)
    np.testing.assert_array_equal(t2["z"].to_numpy(), df["z"].to_numpy())
