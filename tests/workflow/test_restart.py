"""The run rule is restartable: a run killed after a checkpoint is resumed (--resume)
by the next snakemake call; a finished run (run.json status done) is not redone.
The backend is a fake `yade` ($IMMERSED_YADE) that honours the avalanche.py contract."""
import json
import os
import sys

from wf_helpers import job_counts, make_tree, snakemake

from immersed import run_backend

FAKE = r'''
import json, os, sys
a = sys.argv
out = a[a.index("--out") + 1]
assert a[1:3] == ["-n", "-x"] and a[3] == "cases/yade/avalanche.py", a
with open(os.path.join(out, "calls.txt"), "a") as fh:
    fh.write(" ".join(a[4:]) + "\n")
if "--resume" not in a:                       # first attempt: checkpoint, partial output, killed
    open(os.path.join(out, "checkpoint-000100.yade"), "w").write("state")
    open(os.path.join(out, "grains.parquet"), "w").write("partial")
    sys.exit(137)
assert os.path.exists(os.path.join(out, "checkpoint-000100.yade"))
for f in ("grains.parquet", "contacts.parquet", "fluid_profiles.parquet"):
    open(os.path.join(out, f), "w").write("data")
json.dump({"status": "done"}, open(os.path.join(out, "run.json"), "w"))
'''


def test_killed_run_resumes_and_finished_run_is_kept(tmp_path):
    tree = make_tree(tmp_path / "wf")
    beds = os.path.join(tree, "results", "smoke", "beds")
    os.makedirs(beds)
    for n in ("0.57", "0.62"):
        for ext in ("parquet", "json"):
            open(os.path.join(beds, f"bed_nu{n}.{ext}"), "w").write("bed")
    open(os.path.join(beds, "removal_curve.csv"), "w").write("n_removed,nu\n0,0.63\n")
    fake = tmp_path / "fake_yade.py"
    fake.write_text(FAKE)
    env = {"IMMERSED_YADE": f"{sys.executable} {fake}"}
    target = "results/smoke/yade/nu0.57_th26/run.json"
    rd = os.path.join(tree, os.path.dirname(target))

    p1 = snakemake(tree, "-c1", target, "--configfile", "workflow/config/smoke.yaml", env=env, check=False)
    assert p1.returncode != 0
    assert os.path.exists(os.path.join(rd, "checkpoint-000100.yade"))      # survives the failure
    assert not os.path.exists(os.path.join(rd, "grains.parquet"))          # partial output removed
    log = open(os.path.join(tree, "logs", "smoke", "yade", "nu0.57_th26.log")).read()
    assert "fresh start" in log and "status 137" in log

    snakemake(tree, "-c1", target, "--configfile", "workflow/config/smoke.yaml", env=env)
    calls = open(os.path.join(rd, "calls.txt")).read().splitlines()
    assert len(calls) == 2 and "--resume" not in calls[0] and calls[1].endswith("--resume")
    assert calls[1].startswith("--bed results/smoke/beds/bed_nu0.57.parquet --profile smoke --theta 26 --out results/smoke/yade/nu0.57_th26")
    assert "resuming from" in open(os.path.join(tree, "logs", "smoke", "yade", "nu0.57_th26.log")).read()

    p3 = snakemake(tree, "-n", target, "--configfile", "workflow/config/smoke.yaml", env=env)
    assert job_counts(p3.stdout) == {} and "Nothing to be done" in p3.stdout + p3.stderr


def test_run_backend_checks(tmp_path, monkeypatch):
    d = tmp_path / "run"
    d.mkdir()
    assert run_backend.find_checkpoint(str(d)) is None
    (d / "checkpoints").mkdir()
    assert run_backend.find_checkpoint(str(d)) is None                  # empty folder: no checkpoint
    (d / "checkpoints" / "s1").write_text("x")
    assert run_backend.find_checkpoint(str(d)).endswith("checkpoints")
    assert "missing outputs" in run_backend.check_outputs(str(d))
    for f in run_backend.RAW_FILES:
        (d / f).write_text("x")
    (d / "run.json").write_text(json.dumps({"status": "running"}))
    assert "status 'running'" in run_backend.check_outputs(str(d))
    (d / "run.json").write_text(json.dumps({"status": "done"}))
    assert run_backend.check_outputs(str(d)) is None
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    argv = run_backend.backend_argv("yade", "b.parquet", "quick", "26", "o", True)
    assert argv[-12:] == ["-n", "-x", "cases/yade/avalanche.py", "--bed", "b.parquet", "--profile",
                          "quick", "--theta", "26", "--out", "o", "--resume"]
    # the rule's threads (OMP_NUM_THREADS) reach the fluid as a parameter: YADE resets the
    # variable to 1 unless started with -j
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    for backend in ("yade", "liggghts"):
        argv = run_backend.backend_argv(backend, "b.parquet", "quick", "26", "o", False)
        assert argv[-2:] == ["--set", "threads=3"], argv


MISMATCH = r'''
import json, os, sys
a = sys.argv
out = a[a.index("--out") + 1]
with open(os.path.join(out, "calls.txt"), "a") as fh:
    fh.write(" ".join(a[4:]) + "\n")
if "--resume" in a:                           # the checkpoint is another run's: refuse (runident)
    print("avalanche.py: error: --resume: the checkpoint belongs to another run: eta: ...", file=sys.stderr)
    sys.exit(65)
for f in ("grains.parquet", "contacts.parquet", "fluid_profiles.parquet"):
    open(os.path.join(out, f), "w").write("data")
json.dump({"status": "done"}, open(os.path.join(out, "run.json"), "w"))
'''


def test_a_checkpoint_of_another_run_is_not_resumed(tmp_path):
    """The driver refuses a checkpoint of another run with exit status 65 (another bed, theta
    or physics parameter: immersed/runident.py); run_backend then starts the run from the
    bed instead of failing or, worse, finishing the old run under the new name. Any other
    failure of a resumed run is reported as it is (no retry)."""
    out = tmp_path / "run"
    (out / "checkpoint").mkdir(parents=True)
    (out / "checkpoint" / "state.json").write_text("{}")
    fake = tmp_path / "fake_yade.py"
    fake.write_text(MISMATCH)
    env = dict(os.environ, IMMERSED_YADE=f"{sys.executable} {fake}")
    import subprocess
    p = subprocess.run([sys.executable, run_backend.__file__, "--backend", "yade", "--bed", "b.parquet",
                        "--profile", "smoke", "--theta", "26", "--out", str(out)], env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    calls = (out / "calls.txt").read_text().splitlines()
    assert len(calls) == 2 and calls[0].endswith("--resume") and not calls[1].endswith("--resume")
    assert "belongs to another run: starting from the bed" in p.stdout
    fake.write_text(MISMATCH.replace("sys.exit(65)", "sys.exit(3)"))
    (out / "calls.txt").unlink()
    p = subprocess.run([sys.executable, run_backend.__file__, "--backend", "yade", "--bed", "b.parquet",
                        "--profile", "smoke", "--theta", "26", "--out", str(out)], env=env,
                       capture_output=True, text=True)
    assert p.returncode == 3 and len((out / "calls.txt").read_text().splitlines()) == 1


def test_identity_without_a_parameter_added_later_means_its_old_behaviour(tmp_path):
    """A checkpoint written before pre_relax existed (its identity has no such key) was
    relaxed: it resumes under pre_relax true, and is another run under pre_relax false."""
    import pandas as pd
    from immersed import runident
    bed = pd.DataFrame({"id": [0], "x": [0.0], "y": [0.0], "z": [1e-3], "r": [5e-4], "fixed": [False]})
    P = {"eta": 0.0025, "kn": 1e4, "t_end": 1.0}
    old = runident.identity(bed, {"L_x": 1.0}, P, "yade", "campaign", 26.0)
    runident.write_identity(tmp_path, old)
    now = runident.identity(bed, {"L_x": 1.0}, P | {"pre_relax": True}, "yade", "campaign", 26.0)
    assert runident.differences(tmp_path, now) == []
    off = runident.identity(bed, {"L_x": 1.0}, P | {"pre_relax": False}, "yade", "campaign", 26.0)
    assert runident.differences(tmp_path, off) == ["pre_relax: checkpoint None, now False"]
    assert runident.differences(tmp_path, now | {"parameters": {**now["parameters"], "eta": 0.005}}) == [
        "eta: checkpoint 0.0025, now 0.005"]


SLEEPER = r'''
import os, sys, time
out = sys.argv[sys.argv.index("--out") + 1]
os.makedirs(out, exist_ok=True)
open(os.path.join(out, "backend.pid"), "w").write(str(os.getpid()))
time.sleep(120)
'''


def test_a_killed_workflow_leaves_no_backend_running(tmp_path):
    """run_backend dies with its parent (snakemake execs it) and takes the backend with it: a
    workflow killed with SIGKILL used to leave its run writing into the run folder."""
    import signal
    import subprocess
    import time
    out = tmp_path / "run"
    fake = tmp_path / "fake_yade.py"
    fake.write_text(SLEEPER)
    env = dict(os.environ, IMMERSED_YADE=f"{sys.executable} {fake}")
    # the parent stands in for snakemake: it starts run_backend and is then killed
    parent = subprocess.Popen([sys.executable, "-c", "import subprocess, sys; subprocess.run(sys.argv[1:])",
                               sys.executable, run_backend.__file__, "--backend", "yade", "--bed", "b.parquet",
                               "--profile", "smoke", "--theta", "26", "--out", str(out)], env=env)
    for _ in range(200):
        if (out / "backend.pid").exists() and (out / "backend.pid").read_text():
            break
        time.sleep(0.05)
    pid = int((out / "backend.pid").read_text())
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    for _ in range(100):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        os.kill(pid, signal.SIGKILL)
        raise AssertionError("the backend outlived the killed workflow")
