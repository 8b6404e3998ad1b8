"""cases/yade/avalanche.py: raw outputs in the schema, restart identical to an
uninterrupted run, and bad inputs refused with one error line and no outputs."""
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from immersed import runjson

from postproc.schema import raw_differences

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "cases" / "yade" / "avalanche.py"


def write_lattice_bed(out, name, mobile, H_s, kind):
    """A small bed in the common bed format: a 4 x 4 base layer of fixed grains (d = 6.9e-4 m)
    on the floor, L = 4 d, with the mobile grains `mobile` [(x, y, z, r)] above it, z_base = d
    and the slab height H_s [m]; returns the bed file's path."""
    from immersed import bedio
    d = 6.9e-4
    L = 4 * d
    rows = [((i + 0.5) * d, (j + 0.5) * d, 0.5 * d, 0.5 * d, True) for i in range(4) for j in range(4)]
    rows += [(x, y, z, r, False) for x, y, z, r in mobile]
    g = pd.DataFrame(rows, columns=["x", "y", "z", "r", "fixed"])
    g.insert(0, "id", range(len(g)))
    z_base = d
    mob = g[~g.fixed]
    nu = bedio.slab_packing_fraction(mob.z.to_numpy(), mob.r.to_numpy(), L, L, z_base, z_base + H_s)
    meta = {"L_x": L, "L_y": L, "z_base": z_base, "H_s": H_s, "nu_0": float(nu), "N_mobile": len(mob),
            "N_fixed": int(g.fixed.sum()), "d_mean": d, "seed": 0, "preparation": {"kind": kind},
            "code_version": "test"}
    bedio.write_bed(out, name, g, meta)
    return out / f"{name}.parquet"


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    """A small regular bed in the common bed format (the avalanche script's mechanics do
    not need a random packing, and this keeps the test independent of the preparation):
    a 4 x 4 base layer of fixed grains on the floor, 4 x 4 x 5 mobile grains above it on
    a simple cubic lattice with 2 % gaps, L = 4 d."""
    d = 6.9e-4
    mobile = [((i + 0.5) * d, (j + 0.5) * d, d + (0.51 + 1.02 * k) * d, 0.49 * d)
              for k in range(5) for i in range(4) for j in range(4)]
    return write_lattice_bed(tmp_path_factory.mktemp("beds"), "bed_test", mobile, 5 * 1.02 * d, "test lattice")


def run(bed, out, *extra, timeout=900):
    cmd = ["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26",
           "--out", str(out), *extra]
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=timeout)


def kill_at_first_checkpoint(bed, out, extra, poll_s=0.05, wait_s=30.0):
    """Start the smoke run into `out` and SIGKILL it as soon as its first checkpoint is
    committed (state.json is written last, atomically)."""
    cmd = ["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out",
           str(out), *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    for _ in range(int(wait_s / poll_s)):
        if (out / "checkpoint" / "state.json").exists() or proc.poll() is not None:
            break
        time.sleep(poll_s)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def test_raw_outputs_and_restart(bed, tmp_path):
    a = tmp_path / "a"
    # checkpoints every 1380 DEM steps (60 fluid steps): 8 of them before t_end, each on an
    # iteration that also takes a fluid sample (the sample must be taken once, not lost);
    # 12 ms: without the reload at each checkpoint the resumed run differs by then (6 ms did
    # not show it: contacts are then summed in the same order by chance)
    ck = ["--set", "t_end=0.012", "--set", "checkpoint_every=0.00138", "--set", "sample_fluid=0.00138"]
    p = run(bed, a, *ck)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((a / "run.json").read_text())
    assert r["status"] == "done" and r["derived"]["d_over_dx"] == pytest.approx(10)
    assert list(r)[:len(runjson.KEYS)] == list(runjson.KEYS)   # the run contract's key set, every backend
    g = pd.read_parquet(a / "grains.parquet")
    assert list(g.columns) == ["t", "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "r", "fixed"]
    assert sorted(g.t.unique()) == pytest.approx([0.001 * k for k in range(13)], abs=1e-9)
    c = pd.read_parquet(a / "contacts.parquet")
    assert len(c) > 0 and (c.fn > 0).mean() > 0.5
    f = pd.read_parquet(a / "fluid_profiles.parquet")
    assert sorted(f.t.unique()) == pytest.approx([0.00138 * k for k in range(9)], abs=1e-9)
    assert {"z", "p_f", "ux", "uy", "uz", "solid_fraction"} <= set(f.columns)

    # the same run, killed as soon as its first checkpoint is committed (state.json is written
    # last, atomically; checkpoints every wall second), then resumed
    b = tmp_path / "b"
    kill_at_first_checkpoint(bed, b, ck)
    state = json.loads((b / "checkpoint" / "state.json").read_text())
    assert (b / "checkpoint" / state["scene"]).exists() and 0 < state["t"] < 0.012, "no checkpoint before the kill"
    assert not (b / "run.json").exists()
    # a checkpoint is resumed only by the run that wrote it (immersed/runident.py): another
    # physics parameter, or another theta, is refused with one line and exit status 65 (the
    # workflow then starts from the bed); the checkpoint is left as it was
    for extra, name in ((["--set", "eta=0.03"], "eta"), (["--theta", "27"], "theta_deg")):
        p = run(bed, b, *ck, "--resume", *extra)
        errs = [l for l in p.stderr.splitlines() if "error:" in l]
        assert p.returncode == 65 and len(errs) == 1 and "belongs to another run" in errs[0] and name in errs[0], \
            p.stderr[-2000:]
    assert json.loads((b / "checkpoint" / "state.json").read_text()) == state
    # one writer per run folder: while a run holds its folder, a second writer fails at once (and
    # writes nothing); the lock of a killed writer is released by the kernel with its process
    c = tmp_path / "c"
    cmd_c = ["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26", "--out",
             str(c), "--set", "t_end=1.0"]
    proc = subprocess.Popen(cmd_c, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    for _ in range(1200):
        if (c / ".lock").exists() and (c / ".lock").read_text().strip() == str(proc.pid) or proc.poll() is not None:
            break
        time.sleep(0.05)
    p2 = run(bed, c, "--set", "t_end=1.0")
    assert p2.returncode == 2 and "another process" in p2.stderr and f"pid {proc.pid}" in p2.stderr, p2.stderr[-1000:]
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    p = run(bed, b, *ck, "--resume")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    rb = json.loads((b / "run.json").read_text())
    assert rb["resumed"] is True
    # the cost split counts this process only (the engine's timers are saved with the scene)
    ws = rb["wall_split_s"]
    assert 0 <= ws["fluid"] <= ws["total"] and ws["dem"] >= 0, ws
    # the cost per simulated second is the whole run's (every segment), not the last process's
    assert rb["wall_per_simulated_s"] == pytest.approx(rb["wall_time_s"] / rb["t_end"], rel=1e-9)
    assert rb["wall_time_s"] > ws["total"]     # the killed first process's committed segments count
    # Bitwise identical: every column of every table (raw_differences with no tolerance
    # compares all values exactly). The uninterrupted run reloads each checkpoint it writes,
    # as the resumed process does: before that, loading rebuilt the collider's lists in
    # another order, contact forces were summed in another order and the runs drifted apart
    # chaotically (7e-14 at the first sample, 10 % of the velocities later).
    raw_differences(a, b, {})



@pytest.mark.parametrize("extra, message", [
    (["--set", "colour=red"], "unknown parameter 'colour'"),
    (["--set", "eta=1e-9"], "tau"),
    (["--set", "d_over_dx=7.3"], "whole number"),
    (["--theta", "50"], "--theta"),
    (["--profile", "huge"], "--profile"),
    # 3 steps per contact instead of >= 10: the contacts would not be resolved
    (["--set", "dt_dem=4e-6"], "dt_dem = 4e-06 s is too long for kn = 1e+04 N/m: allowed <= t_c/10"),
    # a fluid step of 69 s (69 million DEM steps: the fluid never stepped) and one shorter
    # than the DEM step (was capped silently at 69 m/s)
    (["--set", "lattice_velocity=1e-6"], "lattice_velocity = 1e-06 m/s must be in [1.43, 69] m/s"),
    (["--set", "lattice_velocity=1e6"], "lattice_velocity = 1e+06 m/s must be in [1.43, 69] m/s"),
    (["--set", "lattice_velocity=1.2"], "Mach <= 0.1"),
])
def test_bad_inputs(bed, tmp_path, extra, message):
    out = tmp_path / "run"
    cmd = ["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26",
           "--out", str(out), *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=300)
    assert p.returncode != 0
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert len(errs) == 1 and message in errs[0], p.stderr[-2000:]
    assert not out.exists(), "no output may be written for a bad input"


def test_missing_bed_and_overlap(bed, tmp_path):
    p = run(tmp_path / "nope.parquet", tmp_path / "run")
    assert p.returncode != 0 and "no such bed file" in p.stderr and not (tmp_path / "run").exists()
    import sys
    from immersed import bedio
    g, meta = bedio.read_bed(bed)
    g = g.copy()
    fixed = g[g.fixed].iloc[0]
    i = g.index[~g.fixed][0]
    g.loc[i, ["x", "y", "z"]] = [fixed.x, fixed.y, fixed.z + 0.2 * fixed.r]
    meta = dict(meta)
    bedio.write_bed(tmp_path, "bad", g, meta)
    p = run(tmp_path / "bad.parquet", tmp_path / "run2")
    assert p.returncode != 0 and "and base grain" in p.stderr and "of the smaller radius" in p.stderr, p.stderr[-1500:]
    assert not (tmp_path / "run2").exists()


def test_heavily_overlapping_grains_refused(bed, tmp_path):
    # two mobile grains nearly on top of each other (a corrupted or hand-edited bed): refused
    # in one line before YADE builds the scene, nothing written
    import sys
    from immersed import bedio
    g, meta = bedio.read_bed(bed)
    g = g.copy()
    mob = g.index[~g.fixed]
    g.loc[mob[1], ["x", "y", "z"]] = g.loc[mob[0], ["x", "y", "z"]].to_numpy() + [0.3 * g.loc[mob[0], "r"], 0, 0]
    bedio.write_bed(tmp_path, "bad", g, dict(meta))
    p = run(tmp_path / "bad.parquet", tmp_path / "run")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode != 0 and len(errs) == 1 and "of the smaller radius (allowed: 5 %" in errs[0], p.stderr[-1500:]
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("what", ["overlap 10 %", "overlap 98 %", "d_mean x2", "d_mean /2", "d_mean 0", "d_min"])
def test_bed_metadata_checked_against_its_grains(bed, tmp_path, what):
    """The json's d_mean (which sets the lattice spacing), d_min and d_max are checked against
    the grains, and overlaps above OVERLAP_MAX (5 %) of the smaller radius are refused: one
    line, nothing written (a d_mean twice the grains' ran at d/dx 5 recorded as 10; a 98 %
    overlap was accepted and threw grains out of the bed)."""
    from immersed import bedio, runsetup
    g, meta = bedio.read_bed(bed)
    g, meta = g.copy(), dict(meta)
    mob = g.index[~g.fixed]
    r = g.loc[mob[0], "r"]
    if what.startswith("overlap"):
        frac = float(what.split()[1]) / 100
        # its downslope neighbour in the bottom layer (lattice i = 1, j = 0: the 5th mobile
        # grain) moved towards grain 0 until they overlap by frac r, clear of every other grain
        g.loc[mob[4], "x"] = g.loc[mob[0], "x"] + 2 * r - frac * r
        words = "of the smaller radius (allowed: 5 %"
    elif what == "d_min":
        meta["d_min"] = 2.2 * r
        words = "d_min"
    else:
        meta["d_mean"] = {"d_mean x2": 2 * meta["d_mean"], "d_mean /2": meta["d_mean"] / 2, "d_mean 0": 0.0}[what]
        words = "d_mean = "
    meta["nu_0"] = bedio.bed_packing_fraction(g, meta)
    bedio.write_bed(tmp_path, "bad", g, meta)
    p = run(tmp_path / "bad.parquet", tmp_path / "run")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 2 and len(errs) == 1 and words in errs[0] and "Traceback" not in p.stderr, p.stderr[-1500:]
    assert not (tmp_path / "run").exists()
    assert runsetup.OVERLAP_MAX == 0.05


def fluid_abort(run, bed, out):
    """A run that g = 3000 m/s2 drives past Mach 0.3 within a few milliseconds (any backend's `run`):
    one error line naming Mach, exit status 1, no traceback, run.json "failed" with the
    reason (never left "running"). Returns run.json."""
    # (lattice_velocity 25 m/s: the least check_coupling allows at this g, Mach 0.1 at sqrt(g d);
    # the grains then fall several d within the millisecond, faster than that)
    p = run(bed, out, "--set", "g=3000", "--set", "lattice_velocity=25", "--set", "t_end=0.05")
    errs = [l for l in p.stderr.splitlines() if "avalanche.py: error:" in l]
    assert p.returncode == 1 and len(errs) == 1 and "Mach" in errs[0], p.stderr[-1500:]
    assert "Traceback" not in p.stderr
    r = json.loads((out / "run.json").read_text())
    assert r["status"] == "failed" and "Mach" in r["error"]
    return r


def test_fluid_abort_marks_the_run_failed(bed, tmp_path):
    r = fluid_abort(run, bed, tmp_path / "run")
    assert 0 < r["t_end"] < 0.05 and (tmp_path / "run" / "grains.parquet").exists()   # the samples so far


def test_damaged_or_planted_checkpoint_refused(bed, tmp_path):
    # a finished run keeps its last checkpoint (at 1380 steps); each damage below must give one
    # line and exit status 65 (the workflow then starts from the bed), and run nothing
    out = tmp_path / "run"
    ck = ["--set", "checkpoint_every=0.00138"]
    p = run(bed, out, "--set", "t_end=0.002", *ck)
    assert p.returncode == 0, p.stderr[-2000:]
    ckpt = out / "checkpoint"
    state = json.loads((ckpt / "state.json").read_text())
    scene = ckpt / state["scene"]
    good = scene.read_bytes()

    def refused(why):
        p = run(bed, out, "--set", "t_end=0.004", *ck, "--resume")
        errs = [l for l in p.stderr.splitlines() if "error:" in l]
        assert p.returncode == 65 and len(errs) == 1 and "cannot be resumed" in errs[0] and why in errs[0], \
            p.stderr[-2000:]
        assert "Traceback" not in p.stderr

    scene.write_bytes(good[: len(good) // 2])                   # truncated scene
    refused(state["scene"])
    (ckpt / "state.json").write_text("{not json")                # damaged commit record
    refused("state.json")
    (ckpt / "state.json").write_text(json.dumps(state))
    # a planted engine command: the scene is data, its PyRunner must be the script's own
    scene.write_bytes(good)
    plant = tmp_path / "plant.py"
    marker = tmp_path / "PWNED"
    command = f"open({str(marker)!r}, 'w').close(); sampler()"
    plant.write_text(f"from yade import O\nO.load({str(scene)!r})\nO.engines[0].command = {command!r}\n"
                     f"O.save({str(scene)!r})\n")
    q = subprocess.run(["yade", "-n", "-x", str(plant)], capture_output=True, text=True, timeout=300)
    assert q.returncode == 0, q.stderr[-2000:]
    refused(state["scene"])                         # the manifest (runident.commit_state) sees it
    # ... and with the manifest rewritten to the planted scene, the engine check does
    from immersed import runident
    planted = dict(state, manifest=state["manifest"] | runident.manifest(ckpt, [state["scene"]]))
    (ckpt / "state.json").write_text(json.dumps(planted))
    refused("not the ones this script builds")
    (ckpt / "state.json").write_text(json.dumps(state))
    assert not marker.exists()
    # the intact checkpoint still resumes
    scene.write_bytes(good)
    p = run(bed, out, "--set", "t_end=0.004", *ck, "--resume")
    assert p.returncode == 0 and json.loads((out / "run.json").read_text())["resumed"] is True, p.stderr[-2000:]


def test_out_that_is_a_file_refused(bed, tmp_path):
    f = tmp_path / "afile"
    f.write_text("keep me")
    p = run(bed, f, "--set", "t_end=0.002")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 2 and len(errs) == 1 and "exists and is not a folder" in errs[0], p.stderr[-1500:]
    assert "Traceback" not in p.stderr and f.read_text() == "keep me"


def test_bed_json_that_is_not_its_grains_refused(bed, tmp_path):
    # a json claiming a cell twice as wide (its grains then fill a quarter of it), or the nu_0
    # of another bed: the run would describe a bed that is not the one simulated
    import sys
    from immersed import bedio
    g, meta = bedio.read_bed(bed)
    for change in ({"nu_0": meta["nu_0"] + 0.01}, {"L_x": 2 * meta["L_x"], "L_y": 2 * meta["L_y"]}):
        bedio.write_bed(tmp_path, "lie", g, {**meta, **change})
        out = tmp_path / "run"
        p = run(tmp_path / "lie.parquet", out, "--set", "t_end=0.002")
        errs = [l for l in p.stderr.splitlines() if "error:" in l]
        assert p.returncode == 2 and len(errs) == 1 and "does not describe these grains" in errs[0], p.stderr[-1500:]
        assert not out.exists()



def check_pre_relax(run_case, bed, tmp_path, rtol):
    """Both drivers: with pre_relax false the grains at t = 0 are the bed's (within rtol: the
    output's digits) and run.json says the relaxation was skipped; by default the relaxation
    has moved them (this lattice bed has 2 % gaps: its top grains settle by ~5 x 0.02 d =
    7e-5 m before t = 0). Returns the two output folders (false, true)."""
    import numpy as np
    from immersed import bedio
    b, _ = bedio.read_bed(bed)
    b = b.sort_values("id").reset_index(drop=True)
    outs = []
    for flag in ("false", "true"):
        out = tmp_path / flag
        p = run_case(bed, out, "--set", "t_end=0.001", "--set", f"pre_relax={flag}")
        assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
        g = pd.read_parquet(out / "grains.parquet")
        g0 = g[g.t == 0].sort_values("id").reset_index(drop=True)
        r = json.loads((out / "run.json").read_text())
        if flag == "true":
            assert (g0.z - b.z).abs().max() > 3e-5 and r["derived"]["pre_relaxation"]["steps"] > 0
        else:
            np.testing.assert_allclose(g0[["x", "y", "z"]].to_numpy(), b[["x", "y", "z"]].to_numpy(), rtol=rtol, atol=0)
            assert r["derived"]["pre_relaxation"]["skipped"] is True and r["parameters"]["pre_relax"] is False
        outs.append(out)
    return outs


def test_pre_relax_false_starts_the_bed_as_given(bed, tmp_path):
    """--set pre_relax=false: the grains at t = 0 are the bed's, exactly (the same t = 0 state
    for another backend, figure S1); by default the relaxation moved them."""
    check_pre_relax(run, bed, tmp_path, rtol=0)


def test_links_per_node_reaches_the_fluid(bed, tmp_path):
    """--set links_per_node=true (with half-way links): the fluid's startup log names the per-node
    links; the profiles' default (false, BFL) keeps the separate pass."""
    short = ["--set", "t_end=0.001", "--set", "pre_relax=false"]
    p = run(bed, tmp_path / "pn", "--set", "interpolated=false", "--set", "links_per_node=true", *short)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "half-way bounce-back per node" in p.stdout, p.stdout[-3000:]
    p = run(bed, tmp_path / "sep", *short)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "(BFL) in a separate pass" in p.stdout, p.stdout[-3000:]


def test_dry_control(bed, tmp_path):
    """--set fluid=none: the same run without the fluid. The outputs follow the raw schema
    (fluid_profiles.parquet empty, with its columns), run.json says fluid none and has no
    lattice numbers, the grains fall under their buoyant weight (gravity scaled by
    (rho_s - rho_f) / rho_s: a missing scale shows in the fall of the bed's top grains), and a
    dry run killed after a checkpoint and resumed equals the uninterrupted one bitwise."""
    a, b = tmp_path / "a", tmp_path / "b"
    ck = ["--set", "fluid=none", "--set", "t_end=0.05", "--set", "checkpoint_every=0.002"]
    p = run(bed, a, *ck)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((a / "run.json").read_text())
    assert r["status"] == "done" and r["parameters"]["fluid"] == "none"
    assert r["derived"]["dt_LBM"] is None and r["derived"]["substeps"] == 1 and r["derived"]["lattice"] == []
    f = pd.read_parquet(a / "fluid_profiles.parquet")
    assert len(f) == 0 and {"z", "p_f", "ux", "uy", "uz", "solid_fraction"} <= set(f.columns)
    g = pd.read_parquet(a / "grains.parquet")
    assert sorted(g.t.unique()) == pytest.approx([0.001 * k for k in range(51)], abs=1e-9)
    # the lattice bed has 2 % gaps: started as given (no relaxation), every mobile grain is
    # free over the first 0.1 ms, so its velocity is the buoyant gravity times t (slope pull
    # and normal fall)
    P = r["parameters"]
    gb = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
    p2 = run(bed, tmp_path / "early", *ck[:2], "--set", "t_end=1e-4", "--set", "sample_grains=1e-4",
             "--set", "pre_relax=false")
    assert p2.returncode == 0, p2.stderr[-2000:]
    e = pd.read_parquet(tmp_path / "early" / "grains.parquet")
    top = e[(~e.fixed) & (e.t.round(7) == 1e-4)]
    assert top.vx.to_numpy() == pytest.approx(gb * 0.438371 * 1e-4, rel=0.02)    # sin 26 deg
    assert top.vz.to_numpy() == pytest.approx(-gb * 0.898794 * 1e-4, rel=0.02)   # cos 26 deg
    # killed as soon as its first checkpoint is committed, then resumed
    kill_at_first_checkpoint(bed, b, ck, poll_s=0.02)
    assert (b / "checkpoint" / "state.json").exists() and not (b / "run.json").exists(), "no kill between checkpoints"
    assert json.loads((b / "checkpoint" / "state.json").read_text())["fluid"] is None
    p = run(bed, b, *ck, "--resume")
    assert p.returncode == 0, p.stderr[-2000:]
    assert raw_differences(a, b, ()) == {}


def test_dry_control_with_grain_drag(bed, tmp_path):
    """--set dry_drag=F: each free grain of the gapped bed (started as given) accelerates
    from rest under its buoyant weight against a linear drag b = 6 pi nu r, so its velocity
    is g_b tau (1 - exp(-t / tau)) along each axis with tau = m / b = 2 rho_s r^2 / (9 nu):
    at t = 3 tau the drag has taken 36 % off the undamped speed g_b t, and a sign error, a
    drag on the wrong body set or a 3 pi for 6 pi shows well outside the 2 % tolerance
    (leapfrog error ~dt / tau = 3 %/2 per step, ~0.2 % at 3 tau). nu is recorded, and is
    F x the bed's mean drag at nu_0."""
    from immersed.yadescene import bed_drag_viscosity
    out = tmp_path / "drag"
    p = run(bed, out, "--set", "fluid=none", "--set", "dry_drag=10", "--set", "t_end=1e-4",
            "--set", "sample_grains=1e-5", "--set", "pre_relax=false")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((out / "run.json").read_text())
    P, nu0 = r["parameters"], r["nu_0"]
    nu = r["derived"]["dry_drag_nu"]
    assert nu == pytest.approx(bed_drag_viscosity(nu0, P["eta"], 10.0), rel=1e-12)
    gb = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
    g = pd.read_parquet(out / "grains.parquet")
    top = g[(~g.fixed) & (g.t.round(8) == 1e-4)]
    tau = 2 * P["rho_s"] * top.r.to_numpy() ** 2 / (9 * nu)
    assert 2.5 < 1e-4 / tau.mean() < 4, tau.mean()          # the test's regime: t ~ 3 tau
    v = gb * tau * (1 - np.exp(-1e-4 / tau))
    assert top.vx.to_numpy() == pytest.approx(v * 0.438371, rel=0.02)    # sin 26 deg
    assert top.vz.to_numpy() == pytest.approx(-v * 0.898794, rel=0.02)   # cos 26 deg


def test_bed_drag_viscosity_hand_value():
    """nu = eta (1 - nu0) F(nu0), van der Hoef's F at nu0 = 0.60: 10 x 0.6 / 0.16 + 0.16 x
    (1 + 1.5 sqrt 0.6) = 37.846, x 0.4 = 15.138 eta (without the (1 - nu0) of the superficial
    velocity it would be 37.8 eta)."""
    from immersed.yadescene import bed_drag_viscosity
    assert bed_drag_viscosity(0.60, 1.0) == pytest.approx(15.138, abs=5e-4)
    assert bed_drag_viscosity(0.60, 0.0025, 2.0) == pytest.approx(2 * 0.0025 * 15.138, rel=5e-5)


def test_dry_drag_needs_the_dry_control(bed, tmp_path):
    p = run(bed, tmp_path / "x", "--set", "dry_drag=1")
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == 2 and len(errs) == 1 and "dry_drag" in errs[0] and "fluid = none" in errs[0], p.stderr
    assert not (tmp_path / "x" / "run.json").exists()


def test_flat_base_rolls_a_sphere(tmp_path):
    """--set base=wall: the bed's fixed grains give way to a flat floor of the grains'
    material at the lowest grain's bottom. One layer of 4 x 4 separated grains on it, tilted
    26 deg from rest: each grain rolls without slipping (mu_s = 0.4 > (2/7) tan 26 deg =
    0.14), so v_x = (5/7) g_b sin(theta) t (a solid sphere, I = 2/5 m r^2), within 3 %
    (the contact springs' start). On the bed's rough base the same grains sit in its
    hollows; on a frictionless floor they would slide at g_b sin(theta) t (40 % faster); a
    floor below the grains would let them fall first."""
    d = 6.9e-4
    mobile = [((i + 0.5) * d, (j + 0.5) * d, d + 0.5 * d, 0.49 * d) for i in range(4) for j in range(4)]
    layer = write_lattice_bed(tmp_path, "layer", mobile, 1.02 * d, "one layer")
    out = tmp_path / "wall"
    p = run(layer, out, "--set", "fluid=none", "--set", "base=wall", "--set", "pre_relax=false",
            "--set", "t_end=0.01", "--set", "sample_grains=1e-3")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    r = json.loads((out / "run.json").read_text())
    P = r["parameters"]
    assert P["base"] == "wall" and r["derived"]["pre_relaxation"]["z_wall"] == pytest.approx(d + 0.01 * d, rel=1e-9)
    gb = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
    g = pd.read_parquet(out / "grains.parquet")
    assert not g.fixed.any() and g.id.nunique() == 16          # the grains only, no base grains, no boxes
    end = g[g.t.round(6) == 0.01]
    assert end.vx.to_numpy() == pytest.approx(5 / 7 * gb * 0.438371 * 0.01, rel=0.03)
    assert end.vz.abs().max() < 1e-3 * end.vx.mean()            # on the floor, not falling or bouncing
    assert len(pd.read_parquet(out / "contacts.parquet")) == 0   # grain-grain contacts only: none here


def test_flat_base_needs_the_dry_control(bed, tmp_path):
    p = run(bed, tmp_path / "x", "--set", "base=wall")
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == 2 and len(errs) == 1 and "base = wall" in errs[0] and "fluid = none" in errs[0], p.stderr
    assert not (tmp_path / "x" / "run.json").exists()


def test_dry_control_is_yade_only(bed, tmp_path):
    """The LIGGGHTS driver refuses fluid=none with one line (the dry control is a YADE run)."""
    p = subprocess.run(["python3", str(REPO / "cases" / "liggghts" / "avalanche.py"), "--bed", str(bed), "--profile",
                        "smoke", "--theta", "26", "--out", str(tmp_path / "l"), "--set", "fluid=none"],
                       capture_output=True, text=True, timeout=120)
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == 2 and len(errs) == 1 and "fluid" in errs[0] and "YADE only" in errs[0], p.stderr
    assert not (tmp_path / "l" / "run.json").exists()


def test_bed_that_is_a_folder_refused(tmp_path):
    p = run(tmp_path, tmp_path / "run")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 2 and len(errs) == 1 and "is a folder: name a bed file" in errs[0], p.stderr[-1000:]


def test_lattice_too_large_for_memory_refused(tmp_path):
    """The paper bed at d/dx 100 (600 x 600 x 3014 nodes, 155 GiB of populations): said with the
    lattice and the memory it needs, not std::bad_alloc."""
    p = run(REPO / "records" / "paper" / "beds_seed1" / "bed_nu0.63.parquet", tmp_path / "run", "--set", "d_over_dx=100")
    errs = [l for l in p.stderr.splitlines() if "error:" in l]
    assert p.returncode == 2 and len(errs) == 1 and "600 x 600 x 3014 needs 155 GiB" in errs[0], p.stderr[-1000:]
    assert not (tmp_path / "run").exists()
