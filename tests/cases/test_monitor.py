"""cases/yade/monitor.py: the progress of a run from its outputs (finished) or from its
checkpoint (running). On a synthetic run of known motion (postproc.synthetic: a dense bed that
creeps, tan psi crossing zero at the imposed t_trig, then flows): the monitor's numbers are the
workflow's (postproc.figures._common.analyse on the finished run), the checkpoint layout (inputs
in checkpoint/run.json, samples split over numbered parts) gives the same series as the finished
outputs, the trigger it prints is the imposed one, and bad input names the problem."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
from postproc import schema, synthetic
from postproc.run_summary import analyse

from postproc import monitor

SCRIPT = str(ROOT / "cases" / "yade" / "monitor.py")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """(finished run folder, the same run as a running one's checkpoint, synthetic meta)."""
    base = tmp_path_factory.mktemp("mon")
    done = base / "done"
    meta = synthetic.make_run(str(done), synthetic.base_meta(nu_0=0.62), t_end=0.6, dt=2e-3,
                              with_contacts=False)
    running = base / "running"
    (running / "checkpoint" / "parts").mkdir(parents=True)
    m = json.loads((done / "run.json").read_text())
    (running / "checkpoint" / "run.json").write_text(json.dumps({**m, "status": "running"}))
    for name, src in (("grains", "grains.parquet"), ("fluid", "fluid_profiles.parquet")):
        df = pd.read_parquet(done / src)
        for k, (lo, hi) in enumerate(((0.0, 0.2), (0.2, 0.45), (0.45, 1.0))):
            part = df[(df["t"] >= lo - 1e-9) & (df["t"] < hi - 1e-9)]
            part.to_parquet(running / "checkpoint" / "parts" / f"{name}.{k:05d}.parquet", index=False)
    return done, running, meta


def _same(a, b):
    """Equal dicts, NaN equal to NaN."""
    return a.keys() == b.keys() and all(a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]) for k in a)


def test_same_numbers_as_the_workflow(runs):
    done, running, meta = runs
    r = schema.load_run(str(done))
    ts_w, trig_w = analyse(r)
    m, g, f, src = monitor.read_progress(done)
    assert src == "outputs"
    ts, trig = monitor.progress(m, g, f, done)
    for c in ("t", "vx_cm", "nu", "eps_zx", "tan_psi", "p_f0"):
        np.testing.assert_array_equal(ts[c].to_numpy(), ts_w[c].to_numpy())
    assert _same(trig, trig_w)
    # the imposed trigger (synthetic.creep_history), within the filter's resolution (9 samples)
    assert trig["t_trig"] == pytest.approx(meta["synthetic"]["t_trig"], abs=9 * 2e-3)
    assert trig["regime"] == "dense" and trig["fails"] == 1.0
    # x_cm_um: the mean displacement of the mobile grains, from the raw positions
    mob = r.grains[~r.grains["fixed"]]
    x = mob.groupby("t")["x"].mean()
    np.testing.assert_allclose(ts["x_cm_um"].to_numpy(), (x.to_numpy() - x.to_numpy()[0]) * 1e6, rtol=1e-12, atol=1e-9)


def test_checkpoint_layout_gives_the_same_series(runs):
    done, running, _ = runs
    m, g, f, src = monitor.read_progress(running)
    assert src == "checkpoint" and m["status"] == "running"
    ts, trig = monitor.progress(m, g, f, running)
    ts_d, trig_d = monitor.progress(*monitor.read_progress(done)[:3], done)
    np.testing.assert_array_equal(ts["tan_psi"].to_numpy(), ts_d["tan_psi"].to_numpy())
    np.testing.assert_array_equal(ts["p_f0"].to_numpy(), ts_d["p_f0"].to_numpy())
    assert _same(trig, trig_d)


def test_a_finished_run_resumed_further_is_read_from_its_checkpoint(runs, tmp_path):
    """A run that finished at 0.3 s (outputs, status done) and was resumed towards a later
    t_end: once its checkpoint is ahead of the outputs the monitor reads the checkpoint, not
    the stale outputs; while it is not ahead, the outputs."""
    import shutil
    done, running, _ = runs
    r = tmp_path / "resumed"
    shutil.copytree(running, r)
    m = json.loads((done / "run.json").read_text())
    (r / "run.json").write_text(json.dumps({**m, "status": "done", "t_end": 0.3}))
    for src in ("grains.parquet", "fluid_profiles.parquet"):
        df = pd.read_parquet(done / src)
        df[df["t"] <= 0.3 + 1e-9].to_parquet(r / src, index=False)
    (r / "checkpoint" / "state.json").write_text(json.dumps({"t": 0.3, "parts": 3}))
    assert monitor.read_progress(r)[3] == "outputs"
    (r / "checkpoint" / "state.json").write_text(json.dumps({"t": 0.55, "parts": 3}))
    _, g, _, src = monitor.read_progress(r)
    assert src == "checkpoint" and g["t"].max() == pytest.approx(0.6)


def test_cli_prints_the_trigger_and_writes_csv(runs, tmp_path):
    done, running, meta = runs
    csv = tmp_path / "ts.csv"
    p = subprocess.run([sys.executable, SCRIPT, str(running), "--every", "0.1", "--csv", str(csv)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert "checkpoint" in lines[0] and "theta 26.0 deg" in lines[0]
    assert len(lines) == 1 + 1 + 7 + 1   # header line, column names, t = 0, 0.1 .. 0.6, trigger
    t_trig = float(lines[-1].split("t_trig ")[1].split(" s")[0])
    assert t_trig == pytest.approx(meta["synthetic"]["t_trig"], abs=9 * 2e-3)
    assert lines[-1].startswith("regime dense, fails:")
    ts = pd.read_csv(csv)
    assert len(ts) == 301 and {"t", "tan_psi", "p_f0", "x_cm_um"} <= set(ts.columns)


@pytest.mark.parametrize("case", ["missing", "empty", "no_samples", "every"])
def test_bad_input(runs, tmp_path, case):
    _, running, _ = runs
    args = [str(tmp_path / "nope")]
    if case == "empty":
        (tmp_path / "e").mkdir()
        args = [str(tmp_path / "e")]
    if case == "no_samples":
        d = tmp_path / "r" / "checkpoint"
        d.mkdir(parents=True)
        (d / "run.json").write_text((running / "checkpoint" / "run.json").read_text())
        args = [str(tmp_path / "r")]
    if case == "every":
        args = [str(running), "--every", "0"]
    p = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    assert p.returncode == 2 and p.stdout == ""
    msg = {"missing": "not a folder", "empty": "checkpoint/run.json", "no_samples": "fewer than 2 grain samples",
           "every": "--every = 0.0 s must be > 0"}[case]
    assert msg in p.stderr and p.stderr.startswith("monitor.py: error:"), p.stderr
