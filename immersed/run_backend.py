"""Run one avalanche simulation for the workflow's `run` rule, restartably.

    python -m immersed.run_backend --backend yade --bed BED.parquet \
        --profile quick --theta 26 --out results/quick/yade/nu0.63_th26

Calls (from the checkout root) the backend's script exactly as its contract says:
    $IMMERSED_YADE -n -x cases/yade/avalanche.py --bed BED --profile P --theta T --out DIR [--resume]
    $IMMERSED_PYTHON cases/liggghts/avalanche.py --bed BED --profile P --theta T --out DIR [--resume]
(both with `--set threads=$OMP_NUM_THREADS` when that is set: the rule's threads go to the fluid)
($IMMERSED_YADE defaults to `yade`, $IMMERSED_PYTHON to this Python), adding --resume when DIR holds a checkpoint: any
entry whose name starts with "checkpoint" (a file, or a non-empty folder). After the
script returns 0 it checks that the four schema files exist and that run.json says
"status": "done"; otherwise it exits non-zero (snakemake then deletes the declared
outputs, never the checkpoints, and the next attempt resumes). A checkpoint that belongs
to another run (another bed, theta or physics parameter: the driver refuses it with exit
status 65, immersed/runident.py) is not resumed: the run starts again from the bed (the
driver then removes the old checkpoint and outputs).

It dies with the process that started it (snakemake: the rule execs it, so that is its
parent) and takes the backend with it: a killed workflow leaves no run writing into the run
folder (PR_SET_PDEATHSIG on Linux). The rule appends to its log (a rerun never truncates
the log of a run that is still going); each attempt starts with a dated line.
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import signal
import subprocess
import sys
import time

from immersed.runident import CHECKPOINT_MISMATCH   # the driver's exit status: the checkpoint belongs to another run
from immersed.runident import RAW_FILES


def find_checkpoint(folder: str) -> str | None:
    """Newest entry of `folder` named checkpoint* (file, or non-empty folder)."""
    if not os.path.isdir(folder):
        return None
    found = []
    for name in os.listdir(folder):
        if not name.startswith("checkpoint"):
            continue
        p = os.path.join(folder, name)
        if os.path.isfile(p) or (os.path.isdir(p) and os.listdir(p)):
            found.append(p)
    return max(found, key=os.path.getmtime) if found else None


def threads_set() -> list[str]:
    """`--set threads=N` from OMP_NUM_THREADS (the rule's `threads:`), for the YADE and LIGGGHTS
    scripts: YADE resets OMP_NUM_THREADS to 1 unless started with -j, and the LIGGGHTS script
    sets it from its `threads` parameter, so the job's threads reach the fluid only this way."""
    n = os.environ.get("OMP_NUM_THREADS", "").strip()
    return ["--set", f"threads={int(n)}"] if n.isdigit() and int(n) >= 1 else []


def backend_argv(backend: str, bed: str, profile: str, theta: str, out: str, resume: bool) -> list[str]:
    if backend == "yade":
        exe = shlex.split(os.environ.get("IMMERSED_YADE", "yade"))
        argv = exe + ["-n", "-x", "cases/yade/avalanche.py", "--bed", bed, "--profile", profile,
                      "--theta", str(theta), "--out", out] + threads_set()
        return argv + (["--resume"] if resume else [])
    if backend == "liggghts":
        exe = shlex.split(os.environ.get("IMMERSED_PYTHON", sys.executable))
        argv = exe + ["cases/liggghts/avalanche.py", "--bed", bed, "--profile", profile, "--theta", str(theta),
                      "--out", out] + threads_set()
        return argv + (["--resume"] if resume else [])
    if backend == "openfoam":
        # the driver's restart state is DIR/case (it resumes when case/constant/ready exists,
        # else starts from the bed), not a checkpoint* entry: always pass --resume
        exe = shlex.split(os.environ.get("IMMERSED_PYTHON", sys.executable))
        return exe + ["cases/openfoam/avalanche.py", "--bed", bed, "--profile", profile, "--theta", str(theta),
                      "--out", out, "--resume"]
    raise SystemExit(f"run_backend.py: error: backend {backend!r} is not implemented "
                     f"(no cases/{backend}/avalanche.py driver in the workflow)")


def check_outputs(out: str) -> str | None:
    """None when the run is complete, else the reason."""
    missing = [f for f in RAW_FILES if not os.path.isfile(os.path.join(out, f))]
    if missing:
        return f"missing outputs in {out}: {', '.join(missing)}"
    try:
        with open(os.path.join(out, "run.json")) as fh:
            status = json.load(fh).get("status")
    except (OSError, ValueError) as e:
        return f"unreadable run.json in {out}: {e}"
    if status != "done":
        return f"run.json in {out} has status {status!r}, not 'done'"
    return None


def die_with_parent(sig=signal.SIGTERM) -> None:
    """Ask the kernel to send `sig` to this process when its parent dies (Linux; elsewhere
    nothing)."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, int(sig))     # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _call(cmd) -> int:
    """Run the backend; it is killed if this process dies (its own PR_SET_PDEATHSIG), and
    terminated if this process is (SIGTERM, SIGINT, SIGHUP forwarded, then this one exits)."""
    p = subprocess.Popen(cmd, preexec_fn=lambda: die_with_parent(signal.SIGKILL))
    stopped = []

    def stop(signum, frame):   # forward; the wait below returns when the backend has exited
        stopped.append(signum)
        p.terminate()
    for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(s, stop)
    rc = p.wait()
    if stopped:
        print(f"run_backend.py: stopped by signal {stopped[0]}: the backend exited with {rc}", file=sys.stderr)
        sys.exit(128 + stopped[0])
    return rc


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="run_backend.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--backend", required=True)
    ap.add_argument("--bed", required=True)
    ap.add_argument("--profile", required=True)
    ap.add_argument("--theta", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    die_with_parent()
    print(f"run_backend.py: {time.strftime('%Y-%m-%d %H:%M:%S')} pid {os.getpid()}", flush=True)
    os.makedirs(a.out, exist_ok=True)
    ck = find_checkpoint(a.out)
    print(f"run_backend.py: {a.backend} {a.out}: " + (f"resuming from {ck}" if ck else "fresh start"),
          flush=True)
    cmd = backend_argv(a.backend, a.bed, a.profile, a.theta, a.out, ck is not None)
    print("run_backend.py: " + " ".join(shlex.quote(c) for c in cmd), flush=True)
    rc = _call(cmd)
    if rc == CHECKPOINT_MISMATCH and "--resume" in cmd:
        print(f"run_backend.py: the checkpoint in {a.out} belongs to another run: starting from the bed", flush=True)
        cmd = backend_argv(a.backend, a.bed, a.profile, a.theta, a.out, False)
        print("run_backend.py: " + " ".join(shlex.quote(c) for c in cmd), flush=True)
        rc = _call(cmd)
    if rc != 0:
        print(f"run_backend.py: error: backend exited with status {rc}", file=sys.stderr)
        return rc
    why = check_outputs(a.out)
    if why:
        print(f"run_backend.py: error: {why}", file=sys.stderr)
        return 3
    print("run_backend.py: done", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
