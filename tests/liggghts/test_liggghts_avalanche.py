"""cases/liggghts/avalanche.py on the YADE case test's bed: raw outputs in the common
schema, kill + resume identical to an uninterrupted run, bad inputs refused with one error
line and no outputs, a fluid abort marks the run failed, no orphan after the driver is
killed. (YADE against LIGGGHTS on the same beds: tests/plugins and figure S1.)"""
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

from immersed import runjson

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
    # segments of 1380 DEM steps (60 fluid steps), fixed in simulated time: 4 boundaries
    # before t_end, each on an iteration that also takes a fluid sample (taken once, not lost)
    ck = ["--set", "t_end=0.006", "--set", "checkpoint_every=0.00138", "--set", "sample_fluid=0.00138"]
    p = run(bed, a, *ck)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((a / "run.json").read_text())
    assert r["status"] == "done" and r["backend"] == "liggghts" and r["derived"]["d_over_dx"] == pytest.approx(10)
    assert r["derived"]["substeps"] == 23 and r["derived"]["tau"] > 0.5
    # the relaxed bed at t = 0 fills its slab as the bed's nu_0 says (runsetup.check_start)
    assert abs(r["derived"]["pre_relaxation"]["nu_start"] - r["nu_0"]) <= 0.0025
    assert list(r)[:len(runjson.KEYS)] == list(runjson.KEYS) and "kappa" in r["derived"]   # the run contract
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
    assert sorted(f.t.unique()) == pytest.approx([0.00138 * k for k in range(5)], abs=1e-9)
    assert list(f.columns) == ["t", "z", "p_f", "ux", "uy", "uz", "solid_fraction"]

    # the same run, killed after its first committed segment, resumed
    b = tmp_path / "b"
    cmd = [sys.executable, str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out", str(b),
           *ck]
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
    # line and exit status 65 (immersed/runident.py), and left as it was
    p = run(bed, b, *ck, "--resume", "--set", "mu_s=0.3")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 65 and len(errs) == 1 and "mu_s" in errs[0], p.stderr[-2000:]
    assert json.loads((b / "checkpoint" / "state.json").read_text()) == state
    p = run(bed, b, *ck, "--resume")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    rb = json.loads((b / "run.json").read_text())
    assert rb["resumed"] is True and rb["segments"] >= 2
    # the cost per simulated second is the whole run's (every segment), not the last process's
    assert rb["wall_per_simulated_s"] == pytest.approx(rb["wall_time_s"] / rb["t_end"], rel=1e-9)
    # Bitwise identical: every column of every table. Every segment, in the uninterrupted run
    # too, starts from the restart files the previous one wrote, and the segments are fixed in
    # simulated time (before, their length followed the wall clock: contact forces were summed
    # in another order after each read_restart, wherever the segments fell).
    raw_differences(a, b, {})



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


def test_a_bed_that_does_not_come_to_rest_is_refused(tmp_path):
    """The pre-relaxation's refusal (relax_ke_refuse): four mobile grains 8 d above the fixed
    base fall under the relaxation's viscous damping (time 1000 dt) at their terminal speed
    g' 1000 dt = 6e-3 m/s, so after its 200000 steps (0.2 s, 1.2 mm < 8 d of fall) the rms
    speed is still above 1e-3 m/s: exit 2, one error line, no outputs of a run."""
    d = 6.9e-4
    hovering = [((2 * i + 1) * d, (2 * j + 1) * d, 9.5 * d, 0.49 * d) for i in range(2) for j in range(2)]
    bed_hover = _yade_case_test().write_lattice_bed(tmp_path, "bed_hover", hovering, 10 * d, "test, hovering grains")
    out = tmp_path / "run"
    p = run(bed_hover, out, "--set", "t_end=0.0005")
    assert p.returncode == 2, p.stdout[-2000:] + p.stderr[-2000:]
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert len(errs) == 1 and "pre-relaxation did not reach rest" in errs[0] and "200000 steps" in errs[0], p.stderr
    left = sorted(f.name for f in out.iterdir())
    assert left == [".lock"], f"the refused attempt left {left}"


def test_fluid_abort_marks_the_run_failed(bed, tmp_path):  # noqa: F811
    # the YADE case's check (one error line, exit 1, run.json "failed"), on this driver
    _yade_case_test().fluid_abort(run, bed, tmp_path / "run")


def _children(pid):
    out = subprocess.run(["ps", "-o", "pid=,ppid=,comm=", "-e"], capture_output=True, text=True).stdout
    return [l.split() for l in out.splitlines() if "liggghts-lbm" in l]


def test_no_orphan_when_the_driver_is_killed(bed, tmp_path):  # noqa: F811
    # SIGKILL to the driver alone (not its process group): its liggghts-lbm child must not run
    # on as an orphan writing into the run folder (PR_SET_PDEATHSIG)
    out = tmp_path / "run"
    cmd = [sys.executable, str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out", str(out),
           "--set", "t_end=1.0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    child = None
    for _ in range(1200):
        kids = [k for k in _children(proc.pid) if k[1] == str(proc.pid)]
        if kids or proc.poll() is not None:
            child = kids[0][0] if kids else None
            break
        time.sleep(0.05)
    assert child is not None, "liggghts-lbm never started"
    proc.kill()
    proc.wait()
    for _ in range(100):
        if not any(k[0] == child for k in _children(proc.pid)):
            break
        time.sleep(0.05)
    alive = any(k[0] == child for k in _children(proc.pid))
    if alive:
        os.killpg(proc.pid, signal.SIGKILL)
    assert not alive, f"liggghts-lbm {child} survived its driver"



def test_pre_relax_false_starts_the_bed_as_given(bed, tmp_path):  # noqa: F811
    """--set pre_relax=false: no relax_block, the grains at t = 0 are the bed's (to the dump's
    12 digits); by default the viscous relaxation moved them (the YADE test's check)."""
    off, on = _yade_case_test().check_pre_relax(run, bed, tmp_path, rtol=1e-11)
    assert "relaxloop" not in (off / "work" / "in.seg0").read_text()
    assert "relaxloop" in (on / "work" / "in.seg0").read_text()


def test_links_per_node_reaches_the_fluid(bed, tmp_path):  # noqa: F811
    """--set links_per_node=true (with half-way links): the input passes links_per_node yes and
    the fluid's startup log names the per-node links; the profile's default passes no."""
    short = ["--set", "t_end=0.001", "--set", "pre_relax=false"]
    out = tmp_path / "pn"
    p = run(bed, out, "--set", "interpolated=false", "--set", "links_per_node=true", *short)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "links_per_node yes" in (out / "work" / "in.seg0").read_text()
    assert "half-way bounce-back per node" in (out / "work" / "log.seg0").read_text()
    out = tmp_path / "sep"
    p = run(bed, out, *short)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "links_per_node no" in (out / "work" / "in.seg0").read_text()


def test_damaged_restart_refused(bed, tmp_path):  # noqa: F811
    """The LIGGGHTS restart and fluid files and the samples so far are in the checkpoint's
    manifest (immersed/runident.py): a restart file truncated or with one byte flipped is
    refused before LIGGGHTS reads it, with one line and exit 65 (a truncated one used to exit
    1, which the workflow retried forever; a flipped byte was resumed on another trajectory)."""
    import shutil
    out = tmp_path / "run"
    ck = ["--set", "t_end=0.004", "--set", "checkpoint_every=0.00138"]
    p = run(bed, out, *ck)
    assert p.returncode == 0, p.stderr[-2000:]
    state = json.loads((out / "checkpoint" / "state.json").read_text())
    restart = out / "checkpoint" / f"restart.{state['step']}"
    assert f"checkpoint/restart.{state['step']}" in state["manifest"]
    assert any(n.startswith("work/samples/") for n in state["manifest"])
    good = restart.read_bytes()
    (out / "run.json").unlink()
    for damage, words in ((good[: len(good) // 2], "bytes"), (good[:100] + bytes([good[100] ^ 1]) + good[101:],
                                                                "checksum")):
        restart.write_bytes(damage)
        p = run(bed, out, "--set", "t_end=0.006", "--set", "checkpoint_every=0.00138", "--resume")
        errs = [l for l in p.stderr.splitlines() if "error:" in l]
        assert p.returncode == 65 and len(errs) == 1 and restart.name in errs[0] and words in errs[0], p.stderr[-2000:]
    restart.write_bytes(good)
    # a deleted grain sample of an earlier segment is refused too
    sample = out / sorted(n for n in state["manifest"] if n.endswith(".dump"))[0]
    keep = sample.read_bytes()
    sample.unlink()
    p = run(bed, out, "--set", "t_end=0.006", "--set", "checkpoint_every=0.00138", "--resume")
    assert p.returncode == 65 and "is missing" in p.stderr, p.stderr[-2000:]
    sample.write_bytes(keep)
    p = run(bed, out, "--set", "t_end=0.006", "--set", "checkpoint_every=0.00138", "--resume")
    assert p.returncode == 0, p.stderr[-2000:]
    shutil.rmtree(out)
