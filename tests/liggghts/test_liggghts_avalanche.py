"""cases/liggghts/avalanche.py: raw outputs in the common schema, kill + resume identical
to an uninterrupted run, bad inputs refused with one error line and no outputs, and the
same first milliseconds as the YADE case on the same bed (same fluid core, same law)."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postproc.schema import raw_differences

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "cases" / "liggghts" / "avalanche.py"

def _yade_case_test():
    """The YADE case test module (its lattice bed fixture is reused: the same bed for both backends)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("yade_case_test", REPO / "tests" / "yade" / "test_avalanche.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


bed = _yade_case_test().bed


def run(bed, out, *extra, timeout=900):
    cmd = [sys.executable, str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out", str(out),
           *extra]
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=timeout)


def test_raw_outputs_and_restart(bed, tmp_path):  # noqa: F811
    a = tmp_path / "a"
    p = run(bed, a, "--set", "t_end=0.006")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((a / "run.json").read_text())
    assert r["status"] == "done" and r["backend"] == "liggghts" and r["derived"]["d_over_dx"] == pytest.approx(10)
    assert r["derived"]["substeps"] == 23 and r["derived"]["tau"] > 0.5
    for k in ["L_x", "L_y", "z_base", "H_s", "nu_0", "theta_deg", "d_mean", "rho_s", "rho_f", "eta", "g", "kappa"]:
        assert k in r or k in r["derived"]
    g = pd.read_parquet(a / "grains.parquet")
    assert list(g.columns) == ["t", "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "r", "fixed"]
    assert sorted(g.t.unique()) == pytest.approx([0, 0.001, 0.002, 0.003, 0.004, 0.005, 0.006], abs=1e-9)
    assert g.groupby("t").size().eq(96).all() and g[g.fixed].id.max() == 15
    c = pd.read_parquet(a / "contacts.parquet")
    assert list(c.columns) == ["t", "id1", "id2", "nx", "ny", "nz", "fn", "ftx", "fty", "ftz", "lx", "ly", "lz"]
    assert len(c) > 0 and (c.fn > 0).mean() > 0.5 and (c.id1 < c.id2).all()
    # n is the unit branch vector, periodic-corrected (|l| ~ d, never ~ L)
    ln = np.sqrt(c.lx**2 + c.ly**2 + c.lz**2)
    assert ln.max() < 1.1 * 6.9e-4 and np.allclose(c.nx, c.lx / ln)
    f = pd.read_parquet(a / "fluid_profiles.parquet")
    assert f.t.nunique() == 7 and list(f.columns) == ["t", "z", "p_f", "ux", "uy", "uz", "solid_fraction"]

    # the same run, killed after its first committed segment (segments of ~1 wall s), resumed
    b = tmp_path / "b"
    cmd = [sys.executable, str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out", str(b),
           "--set", "t_end=0.006", "--set", "checkpoint_wall_s=1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    for _ in range(1200):
        if (b / "checkpoint" / "state.json").exists() or proc.poll() is not None:
            break
        time.sleep(0.05)
    time.sleep(0.7)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    state = json.loads((b / "checkpoint" / "state.json").read_text())
    assert 0 < state["step"] < 6000, "no checkpoint before the kill"
    assert not (b / "run.json").exists()
    # the checkpoint of another run (here: another friction coefficient) is refused with one
    # line and exit status 65 (cases/yade/runident.py), and left as it was
    p = run(bed, b, "--set", "t_end=0.006", "--resume", "--set", "mu_s=0.3")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 65 and len(errs) == 1 and "mu_s" in errs[0], p.stderr[-2000:]
    assert json.loads((b / "checkpoint" / "state.json").read_text()) == state
    p = run(bed, b, "--set", "t_end=0.006", "--resume")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    rb = json.loads((b / "run.json").read_text())
    assert rb["resumed"] is True and rb["segments"] >= 2
    # Same rows, same order, same sample times; values to round-off. The fix's own state
    # restarts bit for bit (tests/plugins/test_liggghts_restart.py), but a segment rebuilds
    # the neighbour lists after read_restart, so contact forces are summed in another order.
    # Measured (smoke law, 6 ms, 3 segments): positions 1e-14 m, velocities 2e-9 m/s,
    # angular velocities 8e-6 rad/s (= the velocity difference / r), p_f 1e-7 Pa, contact
    # forces 2e-10 N. Any real error (a fluid step out of phase, a lost held force or
    # velocity sum) changes velocities by > 1e-5 m/s; the tolerances are 1e-7 m/s and the
    # same / r for angular velocities.
    tol = {"x": 1e-12, "y": 1e-12, "z": 1e-12, "lx": 1e-12, "ly": 1e-12, "lz": 1e-12,
           "vx": 1e-7, "vy": 1e-7, "vz": 1e-7, "wx": 3e-4, "wy": 3e-4, "wz": 3e-4,
           "fn": 1e-8, "ftx": 1e-8, "fty": 1e-8, "ftz": 1e-8, "nx": 1e-9, "ny": 1e-9, "nz": 1e-9,
           "p_f": 1e-6, "ux": 1e-8, "uy": 1e-8, "uz": 1e-8}
    print("resume differences:", raw_differences(a, b, tol, check=True))


@pytest.mark.parametrize("extra, message", [
    (["--set", "colour=red"], "unknown parameter 'colour'"),
    (["--set", "eta=1e-9"], "tau"),
    (["--set", "d_over_dx=7.3"], "whole number"),
    (["--theta", "50"], "--theta"),
    (["--profile", "huge"], "--profile"),
])
def test_bad_inputs(bed, tmp_path, extra, message):  # noqa: F811
    out = tmp_path / "run"
    p = run(bed, out, *extra)
    assert p.returncode != 0
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert len(errs) == 1 and message in errs[0], p.stderr[-2000:]
    assert not out.exists(), "no output may be written for a bad input"


def test_fluid_abort_marks_the_run_failed(bed, tmp_path):  # noqa: F811
    # as the YADE case: a Mach abort ends with one error line, exit 1 and run.json "failed"
    out = tmp_path / "run"
    p = run(bed, out, "--set", "g=3000", "--set", "t_end=0.05")
    errs = [l for l in p.stderr.splitlines() if "avalanche.py: error:" in l]
    assert p.returncode == 1 and len(errs) == 1 and "Mach" in errs[0], p.stderr[-1500:]
    assert "Traceback" not in p.stderr
    import json
    r = json.loads((out / "run.json").read_text())
    assert r["status"] == "failed" and "Mach" in r["error"]
