"""tests/openfoam fixtures (the helpers are in of_helpers.py)."""
import shutil
import subprocess

import pytest

from immersed import bedio
from of_helpers import ROOT


@pytest.fixture(scope="session")
def smoke_bed(tmp_path_factory):
    """A smoke bed made with the project's preparation (cases/yade/prepare.py, ~30 s)."""
    if shutil.which("yade") is None:
        pytest.skip("yade not on PATH: run inside the project runtime (containers/run)")
    out = tmp_path_factory.mktemp("ofbeds")
    p = subprocess.run(["yade", "-n", "-x", str(ROOT / "cases" / "yade" / "prepare.py"), "--profile", "smoke",
                        "--out", str(out), "--nu0", "0.60", "--seed", "3"], capture_output=True, text=True,
                       timeout=900, cwd=ROOT)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out / f"{bedio.bed_stem(0.60)}.parquet"
