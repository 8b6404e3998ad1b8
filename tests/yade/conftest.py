import json
import os
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.fixture
def run_yade():
    """Run a script of this folder in batch YADE; return the dict it printed as RESULT. This
    folder goes first on the script's PYTHONPATH (YADE does not put a script's folder on
    sys.path), so the scripts import its helper modules (yade_scenes) by name."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))

    def run(script, *args, timeout=600):
        p = subprocess.run(["yade", "-n", "-x", str(HERE / script), *map(str, args)], capture_output=True,
                           text=True, errors="replace", timeout=timeout, env=env)
        lines = [l for l in p.stdout.splitlines() if l.startswith("RESULT ")]
        assert p.returncode == 0 and lines, p.stdout[-3000:] + p.stderr[-3000:]
        return json.loads(lines[-1][7:])
    return run
