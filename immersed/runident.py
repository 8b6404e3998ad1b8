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
           "STATE_FILE", "commit_state", "read_state", "confined", "manifest", "verify_manifest"]

RUN_CONTROL = ("t_end", "checkpoint_every", "progress_wall_s", "threads")
# parameters added to the run profiles after checkpoints were written: an identity without
# one was written by a version that always did what its value here does
ADDED_PARAMETERS = {"pre_relax": True, "fluid": "lbm", "dry_drag": 0.0, "base": "grains",
                    "solver": "DPMFoam", "links_per_node": False}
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
MANIFEST = "manifest"        # state.json's list of every file of the checkpoint: {name: {size, sha256}}


def _digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 22), b""):
            h.update(block)
    return h.hexdigest()


def confined(base: Path, name) -> Path:
    """base / name for a file name of a checkpoint, or ValueError when the name is not a plain
    relative path that stays inside `base` (absolute, '..', a symbolic link anywhere on the way,
    or not a string)."""
    if not isinstance(name, str) or not name or name.startswith("/") or "\\" in name:
        raise ValueError(f"file name {name!r} is not a relative path inside the checkpoint")
    parts = Path(name).parts
    if any(p in ("..", ".") for p in parts):
        raise ValueError(f"file name {name!r} leaves the checkpoint folder")
    path, cur = Path(base) / name, Path(base)
    for p in parts:
        cur = cur / p
        if cur.is_symlink():
            raise ValueError(f"file name {name!r} goes through a symbolic link")
    return path


def manifest(base: Path, names, known: dict | None = None) -> dict:
    """{name: {"size", "mtime_ns", "sha256"}} of the files `names` (relative to `base`). An
    entry of `known` (the previous checkpoint's manifest) whose file has the same size and
    modification time is taken over without reading the file again (sample files written in
    earlier segments)."""
    out = {}
    for n in sorted(set(names)):
        f = confined(base, n)
        st = f.stat()
        old = (known or {}).get(n)
        if isinstance(old, dict) and old.get("size") == st.st_size and old.get("mtime_ns") == st.st_mtime_ns:
            out[n] = old
        else:
            out[n] = {"size": st.st_size, "mtime_ns": st.st_mtime_ns, "sha256": _digest(f)}
    return out


def commit_state(ckpt: Path, state: dict, files=(), base: Path | None = None) -> None:
    """Commit a checkpoint: write ckpt/state.json atomically, after every file it names. Its
    manifest lists `files` (names relative to `base`, default the checkpoint folder) and the
    checkpoint's identity.json, each with its size and SHA-256: read_state accepts the state
    only when every listed file is there, unchanged, inside `base`."""
    from immersed import bedio
    ckpt = Path(ckpt)
    base = Path(base) if base is not None else ckpt
    ident = str((ckpt / IDENTITY_FILE).relative_to(base))
    state[MANIFEST] = manifest(base, [*files, ident], state.get(MANIFEST))
    bedio.write_json(ckpt / STATE_FILE, state)


def verify_manifest(state: dict, base: Path) -> None:
    """ValueError naming the first file of the state's manifest that is missing, outside
    `base`, of another size or another checksum."""
    man = state.get(MANIFEST)
    if not isinstance(man, dict) or not man:
        raise ValueError("no manifest (written by an older version?)")
    for name, want in sorted(man.items()):
        f = confined(base, name)
        if not f.is_file():
            raise ValueError(f"{name} is missing")
        if not isinstance(want, dict) or f.stat().st_size != want.get("size"):
            raise ValueError(f"{name} has {f.stat().st_size} bytes, the manifest says {want.get('size') if isinstance(want, dict) else want}")
        if _digest(f) != want.get("sha256"):
            raise ValueError(f"{name} does not match its checksum (changed or damaged)")


def read_state(ckpt: Path, prog: str, check=None, base: Path | None = None) -> dict:
    """The committed state of a checkpoint; a missing, unreadable or inconsistent state.json
    (`check(state)` raising ValueError), or a manifest that the files do not match
    (verify_manifest: every file present, inside the folder, of its size and checksum, the
    identity included), ends the run with one line and exit 65 (unreadable_checkpoint),
    before anything is loaded or touched."""
    ckpt = Path(ckpt)
    try:
        if ckpt.is_symlink():
            raise ValueError("the checkpoint folder is a symbolic link")
        state = json.loads((ckpt / STATE_FILE).read_text())
        if not isinstance(state, dict):
            raise ValueError("not a JSON object")
        verify_manifest(state, Path(base) if base is not None else ckpt)
        if check is not None:
            check(state)
        return state
    except (OSError, ValueError, KeyError, TypeError) as e:
        unreadable_checkpoint(prog, ckpt, f"{STATE_FILE}: {e}")
