import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "build" / "bin" / "liggghts-lbm"


@pytest.fixture
def run_liggghts(tmp_path):
    """Run an input script text in liggghts-lbm (in tmp_path); return the CompletedProcess."""
    def run(text, *var, exe=BIN, timeout=300, name="in.test"):
        (tmp_path / name).write_text(text)
        cmd = [str(exe), "-in", name]
        for k, v in var:
            cmd += ["-var", k, str(v)]
        return subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=timeout)
    return run
