"""What makes a run folder the run it claims to be: the identity of a run, checked before a
checkpoint is resumed, and the one-writer lock of the folder. Used by every backend driver
(cases/{yade,liggghts,openfoam}/avalanche.py) and, through the exit status, by the
workflow's run_backend.py.

Identity (`identity`): a digest of the bed (its grains, sorted by id, and its json), the
backend, theta and every resolved parameter except the run-control ones (RUN_CONTROL: t_end,
checkpoint and progress intervals, threads: a run may be continued to a later t_end, or
with other intervals or thread counts, and stays the same run), plus the profile name. A
driver writes it as DIR/checkpoint/identity.json when it starts from the bed; on --resume
it compares (`differences`) and, on any difference or a checkpoint without identity,
refuses with one line naming what differs and exits with CHECKPOINT_MISMATCH (65), so that
the workflow knows to start the run again from the bed (and nothing else does).

Lock (`lock_folder`): fcntl.flock on DIR/.lock, taken before anything in DIR is touched
and held for the life of the process. A second writer fails at once with one line naming
the holder's pid. The kernel releases the lock when its process dies (killed included),
so a lock file left behind is never mistaken for a live writer and is never removed.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
from pathlib import Path

import numpy as np

from immersed.bedio import write_json
from immersed.rawschema import RAW_FILES   # re-exported: the run contract

__all__ = ["RUN_CONTROL", "CHECKPOINT_MISMATCH", "RAW_FILES", "identity", "write_identity", "differences",
           "refuse_mismatch", "unreadable_checkpoint", "clear_stale_outputs", "lock_folder", "open_run_folder",
           "STATE_FILE", "commit_state", "read_state"]

RUN_CONTROL = ("t_end", "checkpoint_every", "progress_wall_s", "threads")
# parameters added to the run profiles after checkpoints were written: an identity without
# one was written by a version that always did what its value here does
ADDED_PARAMETERS = {"pre_relax": True, "fluid": "lbm"}
CHECKPOINT_MISMATCH = 65      # EX_DATAERR: the checkpoint belongs to another run
IDENTITY_FILE = "identity.json"


def _bed_digest(bed, meta) -> str:
    cols = ["id", "x", "y", "z", "r", "fixed"]
    g = bed[cols].sort_values("id")
    h = hashlib.sha256(np.ascontiguousarray(g.to_numpy(np.float64)).tobytes())
    h.update(json.dumps(meta, sort_keys=True, default=str).encode())
    return h.hexdigest()


def identity(bed, meta, P: dict, backend: str, profile: str, theta: float) -> dict:
    """The identity of a run (module docstring): a flat dict of JSON values."""
    phys = {k: v for k, v in sorted(P.items()) if k not in RUN_CONTROL}
    return {"backend": backend, "profile": profile, "theta_deg": float(theta), "bed_sha256": _bed_digest(bed, meta),
            "parameters": json.loads(json.dumps(phys, default=str))}


def write_identity(ckpt: Path, ident: dict) -> None:
    """DIR/checkpoint/identity.json, atomically."""
    ckpt.mkdir(parents=True, exist_ok=True)
    write_json(ckpt / IDENTITY_FILE, ident)


def differences(ckpt: Path, ident: dict) -> list[str]:
    """What differs between the checkpoint's identity and `ident` ('key: checkpoint A, now B'),
    [] when they match; a missing or unreadable identity file is a difference too."""
    try:
        old = json.loads((ckpt / IDENTITY_FILE).read_text())
    except (OSError, ValueError):
        return [f"the checkpoint has no readable {IDENTITY_FILE} (written by an older version or damaged)"]
    out = []
    for k in ("backend", "profile", "theta_deg", "bed_sha256"):
        if old.get(k) != ident[k]:
            a, b = old.get(k), ident[k]
            if k == "bed_sha256":
                a, b = str(a)[:12], str(b)[:12]
            out.append(f"{k}: checkpoint {a}, now {b}")
    po, pn = old.get("parameters", {}), ident["parameters"]
    for k in sorted(set(po) | set(pn)):
        if po.get(k, ADDED_PARAMETERS.get(k)) != pn.get(k, ADDED_PARAMETERS.get(k)):
            out.append(f"{k}: checkpoint {po.get(k)!r}, now {pn.get(k)!r}")
    return out


def unreadable_checkpoint(prog: str, ckpt: Path, what: str) -> None:
    """A checkpoint that cannot be resumed (truncated, damaged, or holding engines the driver
    did not write): one line, exit CHECKPOINT_MISMATCH (the workflow then starts from the bed)."""
    import sys
    print(f"{prog}: error: --resume: the checkpoint in {ckpt} cannot be resumed: {what}; "
          f"start from the bed (without --resume)", file=sys.stderr)
    sys.exit(CHECKPOINT_MISMATCH)


def refuse_mismatch(prog: str, ckpt: Path, diffs: list[str]) -> None:
    """One line naming what differs, exit CHECKPOINT_MISMATCH."""
    import sys
    more = f" (+{len(diffs) - 3} more)" if len(diffs) > 3 else ""
    print(f"{prog}: error: --resume: the checkpoint in {ckpt} belongs to another run: {'; '.join(diffs[:3])}{more}",
          file=sys.stderr)
    sys.exit(CHECKPOINT_MISMATCH)


def clear_stale_outputs(out: Path) -> None:
    """Remove the raw outputs of an earlier attempt from run folder `out` (a run that starts
    from the bed must never leave an old run.json 'done' beside its new checkpoint)."""
    for f in RAW_FILES:
        (out / f).unlink(missing_ok=True)


_held = []   # the open lock files of this process (kept open: closing releases the lock)


def lock_folder(out: Path, die) -> None:
    """Take the one-writer lock of run folder `out` (created if missing) or die(one line)."""
    if out.exists() and not out.is_dir():
        die(f"--out {out} exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        fh = open(out / ".lock", "a+")
    except OSError as e:
        die(f"--out {out}: cannot write the run folder ({e.strerror})")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.seek(0)
        pid = fh.read().strip() or "?"
        fh.close()
        die(f"--out {out}: another process (pid {pid}) is writing this run folder")
    fh.seek(0)
    fh.truncate()
    fh.write(str(os.getpid()))
    fh.flush()
    _held.append(fh)


def open_run_folder(out: Path, ckpt: Path, ident: dict, resume: bool, die, prog: str = "avalanche.py") -> None:
    """What every driver does before it touches its run folder: take the lock, and on a resume
    refuse (exit CHECKPOINT_MISMATCH) a checkpoint in `ckpt` that belongs to another run."""
    lock_folder(out, die)
    if resume:
        diffs = differences(ckpt, ident)
        if diffs:
            refuse_mismatch(prog, ckpt, diffs)


STATE_FILE = "state.json"   # written last, atomically: the commit point of a checkpoint


def commit_state(ckpt: Path, state: dict) -> None:
    """Commit a checkpoint: write ckpt/state.json atomically, after every file it names."""
    from immersed import bedio
    bedio.write_json(Path(ckpt) / STATE_FILE, state)


def read_state(ckpt: Path, prog: str, check=None) -> dict:
    """The committed state of a checkpoint; a missing, unreadable or inconsistent state.json
    (`check(state)` raising ValueError) ends the run with one line and exit 65
    (unreadable_checkpoint)."""
    try:
        state = json.loads((Path(ckpt) / STATE_FILE).read_text())
        if not isinstance(state, dict):
            raise ValueError("not a JSON object")
        if check is not None:
            check(state)
        return state
    except (OSError, ValueError, KeyError, TypeError) as e:
        unreadable_checkpoint(prog, Path(ckpt), f"{STATE_FILE}: {e}")

