"""A checkpoint is one manifest (immersed/runident.py): state.json lists every file of the
checkpoint with its size and SHA-256, names confined to the folder, identity.json included.
Every attack on a committed checkpoint (a file deleted, truncated, a byte flipped, a name that
leaves the folder, a symbolic link, identity.json edited, the manifest rewritten to match an
edited identity) is refused before anything is loaded or touched: one line, exit 65."""
import hashlib
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from immersed import runident

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "cases" / "yade" / "avalanche.py"


class Refused(Exception):
    pass


# ---------------------------------------------------------------- unit level
def test_confined_names(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "f").write_text("x")
    assert runident.confined(tmp_path, "a/f") == tmp_path / "a" / "f"
    for bad in ("../x", "/etc/passwd", "a/../../x", "", None, 3):
        with pytest.raises(ValueError):
            runident.confined(tmp_path, bad)
    os.symlink("/etc", tmp_path / "link")
    with pytest.raises(ValueError, match="symbolic link"):
        runident.confined(tmp_path, "link/passwd")


def test_manifest_round_trip_and_mismatches(tmp_path):
    ck = tmp_path / "checkpoint"
    ck.mkdir()
    (ck / runident.IDENTITY_FILE).write_text('{"theta_deg": 26}')
    (ck / "scene").write_bytes(b"0123456789")
    state = {"scene": "scene"}
    runident.commit_state(ck, state, ["scene"])
    s = json.loads((ck / runident.STATE_FILE).read_text())
    assert set(s["manifest"]) == {"scene", "identity.json"}
    assert s["manifest"]["scene"]["sha256"] == hashlib.sha256(b"0123456789").hexdigest()
    runident.verify_manifest(s, ck)
    (ck / "scene").write_bytes(b"0123456780")             # same size, one byte changed
    with pytest.raises(ValueError, match="checksum"):
        runident.verify_manifest(s, ck)
    (ck / "scene").write_bytes(b"01234")                  # truncated
    with pytest.raises(ValueError, match="5 bytes"):
        runident.verify_manifest(s, ck)
    (ck / "scene").unlink()
    with pytest.raises(ValueError, match="missing"):
        runident.verify_manifest(s, ck)
    with pytest.raises(ValueError, match="no manifest"):
        runident.verify_manifest({"scene": "scene"}, ck)
    with pytest.raises(ValueError, match="leaves"):
        runident.verify_manifest({"manifest": {"../other/scene": {"size": 1, "sha256": ""}}}, ck)


def test_unchanged_files_are_not_read_again(tmp_path, monkeypatch):
    """The previous manifest's entry is reused for a file of the same size and mtime (the
    samples of earlier segments), a rewritten file is hashed again."""
    ck = tmp_path
    (ck / runident.IDENTITY_FILE).write_text("{}")
    (ck / "old").write_text("a")
    state = {}
    runident.commit_state(ck, state, ["old"])
    read = []
    real = runident._digest
    monkeypatch.setattr(runident, "_digest", lambda p: read.append(Path(p).name) or real(p))
    (ck / "new").write_text("b")
    runident.commit_state(ck, state, ["old", "new"])
    assert read == ["new"]


# ---------------------------------------------------------------- attacks on a real run
@pytest.fixture(scope="module")
def dry_checkpoint(tmp_path_factory):
    """A dry YADE run of the smoke bed of the test suite's lattice bed, stopped with a
    committed checkpoint: t_end 4 ms, checkpoints every 1 ms (the last one at 3 ms stays)."""
    from tests.yade.test_avalanche import write_lattice_bed
    d = 6.9e-4
    mobile = [((i + 0.5) * d, (j + 0.5) * d, d + (0.51 + 1.02 * k) * d, 0.49 * d)
              for k in range(3) for i in range(4) for j in range(4)]
    base = tmp_path_factory.mktemp("ck")
    bed = write_lattice_bed(base, "bed", mobile, 3 * 1.02 * d, "test lattice")
    out = base / "run"
    p = subprocess.run(["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta", "26",
                        "--out", str(out), "--set", "fluid=none", "--set", "t_end=0.004",
                        "--set", "checkpoint_every=0.001"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    assert (out / "checkpoint" / "state.json").exists()
    return bed, out


def resume(bed, out, theta="26", t_end="0.006"):
    return subprocess.run(["yade", "-n", "-x", str(SCRIPT), "--bed", str(bed), "--profile", "smoke", "--theta",
                           theta, "--out", str(out), "--set", "fluid=none", "--set", f"t_end={t_end}",
                           "--set", "checkpoint_every=0.001", "--resume"],
                          capture_output=True, text=True, timeout=600)


def snapshot(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _state(ck):
    return json.loads((ck / "state.json").read_text())


def _write_state(ck, s):
    (ck / "state.json").write_text(json.dumps(s))


def _attack_delete_part(ck):
    next(ck.glob("parts/grains.00001.parquet")).unlink()


def _attack_parts_count(ck):
    s = _state(ck)
    s["parts"] = 1
    _write_state(ck, s)


def _attack_truncate_part(ck):
    f = ck / "parts" / "contacts.00000.parquet"
    f.write_bytes(f.read_bytes()[:100])


def _attack_flip_scene_byte(ck):
    f = ck / _state(ck)["scene"]
    b = bytearray(f.read_bytes())
    b[len(b) // 2] ^= 0xFF
    f.write_bytes(bytes(b))


def _attack_escape(ck):
    s = _state(ck)
    s["scene"] = "../../other/checkpoint/" + s["scene"]
    _write_state(ck, s)


def _attack_identity_theta(ck):
    i = json.loads((ck / "identity.json").read_text())
    i["theta_deg"] = 30.0
    (ck / "identity.json").write_text(json.dumps(i))


def _attack_identity_and_manifest(ck):
    """identity.json edited to 30 deg and the manifest rewritten to match it: the scene's
    gravity still says 26 deg."""
    _attack_identity_theta(ck)
    s = _state(ck)
    s["manifest"]["identity.json"] = {"size": (ck / "identity.json").stat().st_size, "mtime_ns": 0,
                                      "sha256": hashlib.sha256((ck / "identity.json").read_bytes()).hexdigest()}
    _write_state(ck, s)


@pytest.mark.parametrize("attack, theta, words", [
    (_attack_delete_part, "26", "grains.00001.parquet is missing"),
    (_attack_parts_count, "26", "manifest lists"),
    (_attack_truncate_part, "26", "contacts.00000.parquet has 100 bytes"),
    (_attack_flip_scene_byte, "26", "does not match its checksum"),
    (_attack_escape, "26", "manifest lists"),
    (_attack_identity_theta, "30", "state.json: identity.json has"),
    (_attack_identity_and_manifest, "30", "tilted 26 deg"),
])
def test_attacks_are_refused(dry_checkpoint, tmp_path, attack, theta, words):
    bed, good = dry_checkpoint
    out = tmp_path / "run"
    shutil.copytree(good, out, symlinks=True)
    (out / "run.json").unlink()
    attack(out / "checkpoint")
    before = snapshot(out)
    p = resume(bed, out, theta=theta)
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == runident.CHECKPOINT_MISMATCH and len(errs) == 1 and words in errs[0], p.stderr[-2000:]
    after = snapshot(out)
    after.pop(".lock", None), before.pop(".lock", None)
    assert after == before, "the refused resume touched the run folder"


def test_symlinked_checkpoint_folder_is_refused(dry_checkpoint, tmp_path):
    bed, good = dry_checkpoint
    out = tmp_path / "run"
    out.mkdir()
    shutil.copytree(good / "checkpoint", tmp_path / "elsewhere")
    os.symlink(tmp_path / "elsewhere", out / "checkpoint")
    p = resume(bed, out)
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == runident.CHECKPOINT_MISMATCH and len(errs) == 1 and "symbolic link" in errs[0], p.stderr


def test_untouched_checkpoint_resumes(dry_checkpoint, tmp_path):
    """The control: the same copy, not attacked, resumes to the new t_end."""
    bed, good = dry_checkpoint
    out = tmp_path / "run"
    shutil.copytree(good, out)
    (out / "run.json").unlink()
    p = resume(bed, out)
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads((out / "run.json").read_text())["t_end"] == pytest.approx(0.006)


def test_resume_to_an_earlier_t_end_is_refused(dry_checkpoint, tmp_path):
    """--resume with a t_end before the checkpoint's time: one line, exit 2, nothing touched
    (it used to end "done" past t_end without a word)."""
    bed, good = dry_checkpoint
    out = tmp_path / "run"
    shutil.copytree(good, out)
    (out / "run.json").unlink()
    before = snapshot(out)
    p = resume(bed, out, t_end="0.002")
    errs = [l for l in p.stderr.splitlines() if "error" in l]
    assert p.returncode == 2 and len(errs) == 1 and "t_end = 0.002 s is before the checkpoint" in errs[0], p.stderr
    after = snapshot(out)
    after.pop(".lock", None), before.pop(".lock", None)
    assert after == before
